// A small streaming JSON writer (analyze and validate --json): objects, arrays, numbers, strings,
// bools. Non-finite numbers (NaN, inf) are written as null, since JSON has no such values. Numbers
// use the shortest representation that reads back to the same double (std::to_chars).
#pragma once

#include <ostream>
#include <string_view>
#include <vector>

namespace liqcrit::io {

class JsonWriter {
 public:
  explicit JsonWriter(std::ostream& os, int indent = 2) : os_(os), indent_(indent) {}

  JsonWriter& beginObject();
  JsonWriter& endObject();
  JsonWriter& beginArray();
  JsonWriter& endArray();
  JsonWriter& key(std::string_view k);
  JsonWriter& value(double v);
  JsonWriter& value(long long v);
  JsonWriter& value(std::size_t v) { return value(static_cast<long long>(v)); }
  JsonWriter& value(int v) { return value(static_cast<long long>(v)); }
  JsonWriter& value(bool v);
  JsonWriter& value(std::string_view v);
  JsonWriter& value(const char* v) { return value(std::string_view(v)); }
  JsonWriter& null();
  // A whole array of numbers on one line (profiles, surfaces).
  JsonWriter& array(const std::vector<double>& v);
  JsonWriter& array(const std::vector<int>& v);
  void flush() { os_.flush(); }

 private:
  void prefix();
  void writeString(std::string_view s);
  void newline();
  struct Level {
    bool isObject;
    bool empty = true;
  };
  std::ostream& os_;
  int indent_;
  std::vector<Level> stack_;
  bool afterKey_ = false;
  bool inline_ = false;
};

}  // namespace liqcrit::io
