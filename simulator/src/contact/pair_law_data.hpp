// The running law's per-pair data, held by the pair list (world_state.hpp) behind one
// interface, so that neither the list nor the neighbour rebuild nor the checkpoints know which
// law runs: PairLawDataFor<Law> keeps the law, each pair's PairConstants and PairState, and runs
// the pair loop over them (compute_contacts.cpp, a template over the law). The World builds it
// once from the scene's law (makePairLawData); every call through the interface is per step or
// per rebuild, never per pair, except energy() (for verification only).
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

#include "liqcrit/sim/checkpoint.hpp"
#include "liqcrit/sim/contact_laws.hpp"
#include "liqcrit/sim/world.hpp"

namespace liqcrit::sim {

// In a rebuild's list of previous pairs: a pair that was not in the previous list.
constexpr std::uint32_t kNewContact = ~std::uint32_t{0};

class PairLawData {
 public:
  virtual ~PairLawData() = default;
  virtual std::size_t size() const = 0;
  // After a neighbour rebuild: new pair k continues the previous list's pair previous[k] (its
  // state is carried over; kNewContact: a fresh state) and has reduced mass reducedMass[k].
  virtual void rebuild(const std::vector<std::uint32_t>& previous,
                       const std::vector<double>& reducedMass) = 0;
  // walls.friction: friction coefficient `mu` for every pair of the list whose second grain
  // j[k] is a glued grain (index >= nFree; the list puts the glued grain of a free-wall pair
  // second and holds no wall-wall pair). Called after each rebuild when the scene sets the key.
  virtual void setWallFriction(const std::vector<std::uint32_t>& j, std::size_t nFree,
                               double mu) = 0;
  // The pair loop: every pair's force and torques, and the per-grain sums (compute_contacts.cpp).
  virtual void computeContacts(World::State& s) = 0;
  // Elastic energy of pair k at overlap delta > 0 (J/m).
  virtual double energy(std::size_t k, double delta, double ri, double rj) const = 0;
  virtual void save(CheckpointWriter& out) const = 0;
  virtual void load(CheckpointReader& in) = 0;
};

template <class Law>
class PairLawDataFor final : public PairLawData {
 public:
  explicit PairLawDataFor(const Law& law) : law_(law) {}
  std::size_t size() const override { return state.size(); }
  void rebuild(const std::vector<std::uint32_t>& previous,
               const std::vector<double>& reducedMass) override {
    std::swap(oldState_, state);
    const std::size_t np = previous.size();
    constants.resize(np);
    state.resize(np);
    for (std::size_t k = 0; k < np; ++k) {
      constants[k] = law_.pairConstants(reducedMass[k]);
      state[k] = previous[k] != kNewContact ? oldState_[previous[k]] : typename Law::PairState{};
    }
  }
  void setWallFriction(const std::vector<std::uint32_t>& j, std::size_t nFree, double mu) override {
    for (std::size_t k = 0; k < constants.size(); ++k)
      if (j[k] >= nFree) constants[k].friction = mu;
  }
  void computeContacts(World::State& s) override;  // compute_contacts.cpp
  double energy(std::size_t k, double delta, double ri, double rj) const override {
    return law_.energy(state[k], delta, ri, rj);
  }
  // The checkpoint keeps each pair's gamma_n (block pair_constants, one double per pair, as
  // before walls.friction); a pair's friction is the scene's, contact.friction on load, and
  // the World sets walls.friction again (World::loadState).
  void save(CheckpointWriter& out) const override {
    std::vector<double> gammaN(constants.size());
    for (std::size_t k = 0; k < constants.size(); ++k) gammaN[k] = constants[k].gammaN;
    out.put("pair_constants", gammaN);
    out.put("pair_state", state);
  }
  void load(CheckpointReader& in) override {
    std::vector<double> gammaN;
    in.get("pair_constants", gammaN);
    const typename Law::PairConstants base = law_.pairConstants(1.0);
    constants.assign(gammaN.size(), base);
    for (std::size_t k = 0; k < gammaN.size(); ++k) constants[k].gammaN = gammaN[k];
    in.get("pair_state", state);
  }
  const Law& law() const { return law_; }

  std::vector<typename Law::PairConstants> constants;
  std::vector<typename Law::PairState> state;

 private:
  Law law_;
  std::vector<typename Law::PairState> oldState_;  // the previous list's, during a rebuild
};

// The data for the scene's law (ContactScales::law).
std::unique_ptr<PairLawData> makePairLawData(const AnyContactLaw& law);

}  // namespace liqcrit::sim
