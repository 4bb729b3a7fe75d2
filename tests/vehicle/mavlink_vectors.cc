// Test vectors for checking our MAVLink 2 codec against node-mavlink (tests/vehicle/node_mavlink_check.cjs):
//
//   mavlink_vectors write OUT.jsonl KEYHEX   every known message, unsigned and signed, as frames
//                                            with the field values each was packed from
//   mavlink_vectors read IN.jsonl KEYHEX     frames written by node-mavlink: each must parse (signed
//                                            ones with the key), decode to the fields beside it, and
//                                            a signed-only parser must refuse the unsigned ones
//
// A line: {"msg": "HEARTBEAT", "id": 0, "signed": false, "hex": "fd09...", "fields": {"type": 2, ...}}
// Field names are the XML's; a char array is a string. Exit status 0 when every frame agrees.
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "vehicle/mavlink_frame.h"
#include "vehicle/mavlink_messages.h"

namespace mav = interceptor::mavlink;
using nlohmann::json;

namespace {

template <class T>
constexpr bool kIsText = mav::WireType<T>::kArray&& std::is_same_v<typename mav::WireType<T>::Element, char>;

template <class T>
json ToJson(const T& value) {
  if constexpr (kIsText<T>) {
    std::string s;
    for (char c : value) {
      if (c == 0) break;
      s.push_back(c);
    }
    return s;
  } else if constexpr (mav::WireType<T>::kArray) {
    json a = json::array();
    for (const auto& e : value) a.push_back(ToJson(e));
    return a;
  } else if constexpr (std::is_same_v<T, char>) {
    return std::string(1, value);
  } else {
    return value;
  }
}

template <class M>
json FieldsJson(const M& msg) {
  json j = json::object();
  mav::ForEachInWireOrder<M>([&](const auto& f) { j[std::string(f.name)] = ToJson(msg.*(f.member)); });
  return j;
}

// Distinct, non-zero values for every field (so that no trimming hides one), within each type's range.
template <class T>
void Fill(T& value, int seed) {
  if constexpr (kIsText<T>) {
    const std::string text = "interceptor " + std::to_string(seed);
    for (std::size_t i = 0; i < value.size(); ++i) value[i] = i < text.size() ? text[i] : 0;
  } else if constexpr (mav::WireType<T>::kArray) {
    int i = 0;
    for (auto& e : value) Fill(e, seed * 7 + i++);
  } else if constexpr (std::is_floating_point_v<T>) {
    value = static_cast<T>(seed * 1.25 - 3.5);
  } else {
    value = static_cast<T>(std::numeric_limits<T>::max() - static_cast<T>(seed * 3 % 100));
  }
}

template <class M>
M Filled(int variant) {
  M msg{};
  int i = 1 + variant * 31;
  mav::ForEachInWireOrder<M>([&](const auto& f) { Fill(msg.*(f.member), i++); });
  return msg;
}

std::string Hex(const std::vector<std::uint8_t>& bytes) {
  std::ostringstream out;
  for (auto b : bytes) out << std::hex << std::setw(2) << std::setfill('0') << int(b);
  return out.str();
}
std::vector<std::uint8_t> Unhex(const std::string& hex) {
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2)
    out.push_back(static_cast<std::uint8_t>(std::stoul(hex.substr(i, 2), nullptr, 16)));
  return out;
}
mav::SigningKey KeyFromHex(const std::string& hex) {
  mav::SigningKey key;
  const auto bytes = Unhex(hex);
  for (std::size_t i = 0; i < key.secret.size() && i < bytes.size(); ++i) key.secret[i] = bytes[i];
  key.link_id = 7;
  return key;
}

// Equal as numbers (floats to their 32-bit precision) or as strings.
bool Same(const json& a, const json& b) {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    return x == y || std::abs(x - y) <= 1e-6 * std::max(1.0, std::abs(x));
  }
  if (a.is_array() && b.is_array()) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!Same(a[i], b[i])) return false;
    return true;
  }
  return a == b;
}

int Write(const std::string& path, const mav::SigningKey& key) {
  std::ofstream out(path);
  mav::Encoder plain(42, mav::kMavCompIdOnboardComputer);
  mav::Encoder signer(42, mav::kMavCompIdOnboardComputer, key);
  const std::uint64_t t_us = 1'765'000'000'000'000ULL;
  std::apply(
      [&](auto... tag) {
        (
            [&] {
              using M = decltype(tag);
              for (int variant = 0; variant < 2; ++variant) {
                const M msg = Filled<M>(variant);
                for (bool sign : {false, true}) {
                  auto& encoder = sign ? signer : plain;
                  json line = {{"msg", std::string(M::kName)},
                               {"id", M::kId},
                               {"signed", sign},
                               {"hex", Hex(encoder.Encode(msg, t_us))},
                               {"fields", FieldsJson(msg)}};
                  out << line.dump() << "\n";
                }
              }
            }(),
            ...);
      },
      mav::KnownMessages{});
  return 0;
}

template <class M>
bool CheckFields(const mav::Frame& frame, const json& expected, std::string& why) {
  const auto msg = mav::Decode<M>(frame);
  if (!msg) return false;
  const json got = FieldsJson(*msg);
  for (const auto& [name, value] : expected.items()) {
    if (!got.contains(name)) {
      why += " no field " + name + ";";
      continue;
    }
    if (!Same(got[name], value)) why += " " + name + ": ours " + got[name].dump() + ", theirs " + value.dump() + ";";
  }
  return true;
}

int Read(const std::string& path, const mav::SigningKey& key) {
  std::ifstream in(path);
  if (!in) {
    std::cerr << "cannot read " << path << "\n";
    return 2;
  }
  int lines = 0, failures = 0;
  std::string text;
  while (std::getline(in, text)) {
    if (text.empty()) continue;
    ++lines;
    const json line = json::parse(text);
    const auto bytes = Unhex(line.at("hex").get<std::string>());
    const bool is_signed = line.at("signed").get<bool>();
    std::vector<mav::Frame> frames;
    mav::Parser parser = is_signed ? mav::Parser(key) : mav::Parser();
    parser.Feed(bytes, frames);
    std::string why;
    if (frames.size() != 1) {
      why = " not parsed";
    } else {
      bool known = false;
      std::apply(
          [&](auto... tag) { ((known = known || CheckFields<decltype(tag)>(frames[0], line.at("fields"), why)), ...); },
          mav::KnownMessages{});
      if (!known) why += " unknown id";
      if (frames[0].is_signed != is_signed) why += " signed flag differs;";
    }
    if (!is_signed) {  // a signed-only link must refuse it
      mav::Parser strict(key);
      std::vector<mav::Frame> refused;
      strict.Feed(bytes, refused);
      if (!refused.empty()) why += " accepted unsigned by a signed link;";
    }
    if (!why.empty()) {
      ++failures;
      std::cerr << line.at("msg").get<std::string>() << (is_signed ? " signed" : "") << ":" << why << "\n";
    }
  }
  std::cout << "mavlink_vectors: " << lines - failures << " of " << lines << " frames from " << path << " agree\n";
  return failures == 0 && lines > 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: mavlink_vectors write|read FILE KEYHEX\n";
    return 2;
  }
  const std::string mode = argv[1];
  const auto key = KeyFromHex(argv[3]);
  if (mode == "write") return Write(argv[2], key);
  if (mode == "read") return Read(argv[2], key);
  std::cerr << "mavlink_vectors: unknown mode " << mode << "\n";
  return 2;
}
