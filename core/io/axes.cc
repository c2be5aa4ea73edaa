// Axis mapping: parsing a signed permutation and applying it to vectors and streams.
#include "core/io/axes.h"

#include <utility>
#include <vector>

#include "core/error.h"

namespace reckon {
namespace {

std::string Trim(const std::string& s) {
  const std::size_t b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const std::size_t e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

}  // namespace

AxisMapping ParseAxisMapping(const std::string& spec, const std::string& where) {
  const std::string usage = "; write three signed sensor axes for collar x (forward), y (right), z (down), each "
                            "sensor axis once, e.g. \"+y,+x,-z\"";
  std::vector<std::string> tokens;
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = spec.find(',', begin);
    tokens.push_back(Trim(spec.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin)));
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  if (tokens.size() != 3) {
    throw InputError(where + ": axis mapping '" + spec + "' has " + std::to_string(tokens.size()) +
                     " entries, not 3" + usage);
  }
  AxisMapping mapping;
  std::array<bool, 3> used = {false, false, false};
  for (int i = 0; i < 3; ++i) {
    std::string t = tokens[i];
    int sign = 1;
    if (!t.empty() && (t[0] == '+' || t[0] == '-')) {
      sign = t[0] == '-' ? -1 : 1;
      t = Trim(t.substr(1));
    }
    int axis = -1;
    if (t == "x" || t == "X") axis = 0;
    if (t == "y" || t == "Y") axis = 1;
    if (t == "z" || t == "Z") axis = 2;
    if (axis < 0) {
      throw InputError(where + ": axis mapping '" + spec + "': '" + tokens[i] + "' is not a signed axis" + usage);
    }
    if (used[axis]) {
      throw InputError(where + ": axis mapping '" + spec + "' uses sensor axis " + std::string(1, "xyz"[axis]) +
                       " twice, so it is not a permutation" + usage);
    }
    used[axis] = true;
    mapping.source[i] = axis;
    mapping.sign[i] = sign;
  }
  return mapping;
}

std::string ToString(const AxisMapping& mapping) {
  std::string s;
  for (int i = 0; i < 3; ++i) {
    if (i > 0) s += ",";
    s += mapping.sign[i] < 0 ? "-" : "+";
    s += "xyz"[mapping.source[i]];
  }
  return s;
}

Vec3 ApplyAxisMapping(const AxisMapping& mapping, const Vec3& sensor) {
  const double in[3] = {sensor.x, sensor.y, sensor.z};
  return {mapping.sign[0] * in[mapping.source[0]], mapping.sign[1] * in[mapping.source[1]],
          mapping.sign[2] * in[mapping.source[2]]};
}

void ApplyAxisMapping(const AxisMapping& mapping, Vec3Series* series) {
  if (mapping.IsIdentity()) return;
  std::vector<double>* in[3] = {&series->x, &series->y, &series->z};
  std::vector<double> out[3];
  for (int i = 0; i < 3; ++i) {
    // Each sensor column is used once, so it can be moved rather than copied.
    out[i] = std::move(*in[mapping.source[i]]);
  }
  for (int i = 0; i < 3; ++i) {
    if (mapping.sign[i] < 0) {
      for (double& v : out[i]) v = -v;
    }
    *in[i] = std::move(out[i]);
  }
}

}  // namespace reckon
