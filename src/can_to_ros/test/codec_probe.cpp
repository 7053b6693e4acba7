// The C++ side of the differential test (test/differential_test.py): reads requests on stdin,
// one per line, and answers on stdout through the generic interface of the generated codecs.
//   D <ns> <id hex> <extended 0|1> <data hex>   ->  <status> <v0> <v1> ...   ("-" absent)
//   E <ns> <id hex> <extended 0|1> <v0> <v1> ... ("-" absent)  ->  <ok 0|1> <data hex> <status> <v0> ...
// Integer signals are printed exactly, others with %.17g.
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "test_codecs.h"

using can_to_ros::codec::DecodeStatus;
using can_to_ros::codec::MessageInfo;
using can_to_ros::codec::SignalValue;

namespace {

void printValues(const MessageInfo& m, const std::vector<SignalValue>& v, std::string* out) {
  char buf[64];
  for (uint16_t i = 0; i < m.n_signals; ++i) {
    const auto& s = m.signals[i];
    if (!v[i].present) {
      *out += " -";
      continue;
    }
    if (s.is_integer && !s.is_float) {
      if (!s.is_signed && s.length == 64 && s.offset >= 0)
        std::snprintf(buf, sizeof buf, " %" PRIu64, static_cast<uint64_t>(v[i].ivalue));
      else
        std::snprintf(buf, sizeof buf, " %" PRId64, v[i].ivalue);
    } else {
      std::snprintf(buf, sizeof buf, " %.17g", v[i].value);
    }
    *out += buf;
  }
}

std::string decodeLine(const MessageInfo& m, const uint8_t* data, uint8_t len) {
  std::vector<SignalValue> v(m.n_signals);
  const DecodeStatus st = m.decode(data, len, v.data());
  std::string out = can_to_ros::codec::toString(st);
  if (st == DecodeStatus::kOk) printValues(m, v, &out);
  return out;
}

}  // namespace

int main() {
  std::ios::sync_with_stdio(false);
  std::string line;
  while (std::getline(std::cin, line)) {
    std::istringstream in(line);
    std::string cmd, ns, id_hex;
    int ext = 0;
    in >> cmd >> ns >> id_hex >> ext;
    const auto* codec = can_to_ros::test::findTestCodec(ns);
    if (!codec) {
      std::cout << "no_such_codec\n";
      continue;
    }
    const uint32_t id = static_cast<uint32_t>(std::strtoul(id_hex.c_str(), nullptr, 16));
    const MessageInfo* m = codec->find(id, ext != 0);
    if (cmd == "D") {
      std::string hex;
      in >> hex;
      uint8_t data[64] = {};
      const size_t n = hex.size() / 2 > 64 ? 64 : hex.size() / 2;
      for (size_t i = 0; i < n; ++i) data[i] = static_cast<uint8_t>(std::stoul(hex.substr(2 * i, 2), nullptr, 16));
      std::cout << (m ? decodeLine(*m, data, static_cast<uint8_t>(n)) : std::string("unknown_id")) << "\n";
    } else if (cmd == "E" && m) {
      std::vector<SignalValue> v(m->n_signals);
      for (uint16_t i = 0; i < m->n_signals; ++i) {
        std::string tok;
        in >> tok;
        if (tok == "-" || tok.empty()) continue;
        v[i].present = true;
        const auto& s = m->signals[i];
        if (s.is_integer && !s.is_float) {
          if (!s.is_signed && s.length == 64 && s.offset >= 0)
            v[i].ivalue = static_cast<int64_t>(std::strtoull(tok.c_str(), nullptr, 10));
          else
            v[i].ivalue = std::strtoll(tok.c_str(), nullptr, 10);
          v[i].value = static_cast<double>(v[i].ivalue);
        } else {
          v[i].value = std::strtod(tok.c_str(), nullptr);
        }
      }
      uint8_t data[64] = {};
      const bool ok = m->encode(v.data(), data);
      std::string hex;
      char b[3];
      for (uint8_t i = 0; i < m->length; ++i) {
        std::snprintf(b, sizeof b, "%02x", data[i]);
        hex += b;
      }
      std::cout << (ok ? 1 : 0) << " " << hex << " " << decodeLine(*m, data, m->length) << "\n";
    } else {
      std::cout << "unknown_id\n";
    }
  }
  return 0;
}
