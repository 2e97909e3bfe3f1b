#include "liqcrit/io/json_writer.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace liqcrit::io {

void JsonWriter::newline() {
  if (inline_) return;
  os_ << '\n';
  for (std::size_t i = 0; i < stack_.size() * static_cast<std::size_t>(indent_); ++i) os_ << ' ';
}

void JsonWriter::prefix() {
  if (afterKey_) {
    afterKey_ = false;
    return;
  }
  if (stack_.empty()) return;
  if (!stack_.back().empty) os_ << (inline_ ? ", " : ",");
  stack_.back().empty = false;
  newline();
}

JsonWriter& JsonWriter::beginObject() {
  prefix();
  os_ << '{';
  stack_.push_back({true});
  return *this;
}

JsonWriter& JsonWriter::endObject() {
  const bool wasEmpty = stack_.back().empty;
  stack_.pop_back();
  if (!wasEmpty) newline();
  os_ << '}';
  if (stack_.empty()) os_ << '\n';
  return *this;
}

JsonWriter& JsonWriter::beginArray() {
  prefix();
  os_ << '[';
  stack_.push_back({false});
  return *this;
}

JsonWriter& JsonWriter::endArray() {
  const bool wasEmpty = stack_.back().empty;
  stack_.pop_back();
  if (!wasEmpty) newline();
  os_ << ']';
  if (stack_.empty()) os_ << '\n';
  return *this;
}

JsonWriter& JsonWriter::key(std::string_view k) {
  prefix();
  writeString(k);
  os_ << ": ";
  afterKey_ = true;
  return *this;
}

static void writeNumber(std::ostream& os, double v) {
  if (!std::isfinite(v)) {
    os << "null";
    return;
  }
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  os.write(buf, end - buf);
}

JsonWriter& JsonWriter::value(double v) {
  prefix();
  writeNumber(os_, v);
  return *this;
}

JsonWriter& JsonWriter::value(long long v) {
  prefix();
  os_ << v;
  return *this;
}

JsonWriter& JsonWriter::value(bool v) {
  prefix();
  os_ << (v ? "true" : "false");
  return *this;
}

JsonWriter& JsonWriter::null() {
  prefix();
  os_ << "null";
  return *this;
}

JsonWriter& JsonWriter::value(std::string_view s) {
  prefix();
  writeString(s);
  return *this;
}

void JsonWriter::writeString(std::string_view s) {
  os_ << '"';
  for (char c : s) {
    switch (c) {
      case '"':
        os_ << "\\\"";
        break;
      case '\\':
        os_ << "\\\\";
        break;
      case '\n':
        os_ << "\\n";
        break;
      case '\t':
        os_ << "\\t";
        break;
      case '\r':
        os_ << "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          os_ << buf;
        } else {
          os_ << c;
        }
    }
  }
  os_ << '"';
}

JsonWriter& JsonWriter::array(const std::vector<double>& v) {
  beginArray();
  inline_ = true;
  for (double x : v) value(x);
  endArray();
  inline_ = false;
  return *this;
}

JsonWriter& JsonWriter::array(const std::vector<int>& v) {
  beginArray();
  inline_ = true;
  for (int x : v) value(x);
  endArray();
  inline_ = false;
  return *this;
}

}  // namespace liqcrit::io
