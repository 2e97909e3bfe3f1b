// The list of pair laws, and the few generic functions over it: which law a scene runs, its
// parameters' check for scene validation, and the names contact.law accepts. Adding a law is
// its file (contact_law.hpp says what it holds) plus its entry here; the pair list, the
// neighbour rebuild, checkpoints and the energy checks then carry it with no other change.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "liqcrit/sim/contact/hertz_tsuji.hpp"
#include "liqcrit/sim/contact/linear_spring_dashpot.hpp"
#include "liqcrit/sim/contact/rolling_resistance.hpp"
#include "liqcrit/sim/scene_def.hpp"

namespace liqcrit::sim {

template <class... Laws>
struct ContactLawList {
  using Any = std::variant<Laws...>;
};

// The registration: the first law whose selectedBy() accepts a scene runs it.
using ContactLaws = ContactLawList<LinearSpringDashpot, RollingSpringDashpot, HertzTsuji>;

// One of the registered laws, with its parameters.
using AnyContactLaw = ContactLaws::Any;

namespace detail {

template <class... Laws>
std::optional<AnyContactLaw> selectLaw(const SceneDef& scene, ContactLawList<Laws...>) {
  std::optional<AnyContactLaw> out;
  (void)((Laws::selectedBy(scene.contact)
              ? (out.emplace(std::in_place_type<Laws>, Laws::fromScene(scene)), true)
              : false) ||
         ...);
  return out;
}

template <class... Laws>
bool checkSelectedLaw(const ContactDef& contact, std::vector<std::string>& problems,
                      ContactLawList<Laws...>) {
  return ((Laws::selectedBy(contact) ? (Laws::check(contact, problems), true) : false) || ...);
}

template <class... Laws>
std::vector<std::string> lawNames(ContactLawList<Laws...>) {
  std::vector<std::string> names;
  auto add = [&](std::string_view n) {
    for (const std::string& m : names)
      if (m == n) return;
    names.emplace_back(n);
  };
  (add(Laws::kName), ...);
  return names;
}

}  // namespace detail

// The values contact.law accepts, in list order, each once.
inline std::vector<std::string> contactLawNames() {
  return detail::lawNames(ContactLaws{});
}
// "linear|...": the accepted values as a scene message lists them.
inline std::string contactLawChoices() {
  std::string all;
  for (const std::string& n : contactLawNames()) all += (all.empty() ? "" : "|") + n;
  return all;
}

// The selected law's problems with the scene's contact values (or, for a contact.law that no
// law accepts, that one).
inline void checkContactLaw(const ContactDef& contact, std::vector<std::string>& problems) {
  if (!detail::checkSelectedLaw(contact, problems, ContactLaws{}))
    problems.push_back("contact.law = " + contact.law + ": expected " + contactLawChoices());
}

// The law a scene runs, with its parameters. The scene must be valid.
inline AnyContactLaw selectContactLaw(const SceneDef& scene) {
  std::optional<AnyContactLaw> law = detail::selectLaw(scene, ContactLaws{});
  if (!law) throw std::logic_error("no contact law accepts contact.law = " + scene.contact.law);
  return *law;
}

}  // namespace liqcrit::sim
