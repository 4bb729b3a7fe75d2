// MAVLink 2 payloads: one generic packer and unpacker for the message structs of
// mavlink_messages.h, driven by each struct's field list in the order of MAVLink's XML.
//
// The wire rules, from the MAVLink 2 serialization spec (mavlink.io/en/guide/serialization.html):
//   - the base fields go on the wire sorted by element size, largest first, stable among equals
//     (an array sorts by its element's size); the extension fields follow in XML order, unsorted;
//   - multi-byte values are little-endian, floats IEEE-754;
//   - CRC_EXTRA is the X.25 CRC of "NAME " then, per base field in wire order, "type name " and,
//     for an array, its length as one byte; folded to a byte as (crc & 0xFF) ^ (crc >> 8).
// CrcExtra<M>() computes it from the field list at compile time; tests/vehicle/mavlink_codec_test.cc
// checks it against the values MAVLink's generators print, and tests/vehicle/node_mavlink_test.sh
// against node-mavlink's.
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <vector>

namespace interceptor::mavlink {

// --- X.25 CRC (CRC-16/MCRF4XX), as MAVLink computes its checksums ---------------------------------
inline constexpr std::uint16_t kCrcInit = 0xFFFF;

constexpr std::uint16_t CrcAccumulate(std::uint8_t byte, std::uint16_t crc) {
  auto tmp = static_cast<std::uint8_t>(byte ^ static_cast<std::uint8_t>(crc & 0xFF));
  tmp = static_cast<std::uint8_t>(tmp ^ static_cast<std::uint8_t>(tmp << 4));
  return static_cast<std::uint16_t>((crc >> 8) ^ (tmp << 8) ^ (tmp << 3) ^ (tmp >> 4));
}
constexpr std::uint16_t CrcAccumulate(std::span<const std::uint8_t> bytes, std::uint16_t crc) {
  for (std::uint8_t b : bytes) crc = CrcAccumulate(b, crc);
  return crc;
}
constexpr std::uint16_t CrcAccumulate(std::string_view text, std::uint16_t crc) {
  for (char c : text) crc = CrcAccumulate(static_cast<std::uint8_t>(c), crc);
  return crc;
}

// --- Field types -----------------------------------------------------------------------------------
// WireType<T>: the XML type name of a field's element, and its array length (1 for a scalar).
template <class T>
struct WireType;
#define INTERCEPTOR_MAVLINK_WIRE_TYPE(T, NAME)      \
  template <>                                       \
  struct WireType<T> {                              \
    using Element = T;                              \
    static constexpr std::string_view kName = NAME; \
    static constexpr std::size_t kLength = 1;       \
    static constexpr bool kArray = false;           \
  };
INTERCEPTOR_MAVLINK_WIRE_TYPE(std::uint8_t, "uint8_t")
INTERCEPTOR_MAVLINK_WIRE_TYPE(std::int8_t, "int8_t")
INTERCEPTOR_MAVLINK_WIRE_TYPE(std::uint16_t, "uint16_t")
INTERCEPTOR_MAVLINK_WIRE_TYPE(std::int16_t, "int16_t")
INTERCEPTOR_MAVLINK_WIRE_TYPE(std::uint32_t, "uint32_t")
INTERCEPTOR_MAVLINK_WIRE_TYPE(std::int32_t, "int32_t")
INTERCEPTOR_MAVLINK_WIRE_TYPE(std::uint64_t, "uint64_t")
INTERCEPTOR_MAVLINK_WIRE_TYPE(std::int64_t, "int64_t")
INTERCEPTOR_MAVLINK_WIRE_TYPE(float, "float")
INTERCEPTOR_MAVLINK_WIRE_TYPE(double, "double")
INTERCEPTOR_MAVLINK_WIRE_TYPE(char, "char")
#undef INTERCEPTOR_MAVLINK_WIRE_TYPE
template <class T, std::size_t N>
struct WireType<std::array<T, N>> {
  using Element = T;
  static constexpr std::string_view kName = WireType<T>::kName;
  static constexpr std::size_t kLength = N;
  static constexpr bool kArray = true;
};

// One field of message M: its XML name, the struct member that holds it, and whether it is an
// extension (after <extensions/> in the XML).
template <class M, class T>
struct Field {
  using Type = T;
  std::string_view name;
  T M::*member;
  bool extension;
};
template <class M, class T>
constexpr Field<M, T> Base(std::string_view name, T M::*member) {
  return {name, member, false};
}
template <class M, class T>
constexpr Field<M, T> Extension(std::string_view name, T M::*member) {
  return {name, member, true};
}

template <class F>
constexpr std::size_t ElementSize() {
  return sizeof(typename WireType<typename F::Type>::Element);
}
template <class F>
constexpr std::size_t FieldSize() {
  return ElementSize<F>() * WireType<typename F::Type>::kLength;
}

// Calls fn(field) for every field of M in wire order.
template <class M, class Fn>
constexpr void ForEachInWireOrder(Fn&& fn) {
  constexpr auto fields = M::Fields();
  for (std::size_t size : {8u, 4u, 2u, 1u}) {
    std::apply(
        [&](const auto&... f) {
          ((!f.extension && ElementSize<std::remove_cvref_t<decltype(f)>>() == size ? fn(f) : void()), ...);
        },
        fields);
  }
  std::apply([&](const auto&... f) { ((f.extension ? fn(f) : void()), ...); }, fields);
}

// The payload's length with every extension, and without any (the MAVLink 1 length).
template <class M>
constexpr std::size_t PayloadLength() {
  std::size_t n = 0;
  ForEachInWireOrder<M>([&](const auto& f) { n += FieldSize<std::remove_cvref_t<decltype(f)>>(); });
  return n;
}
template <class M>
constexpr std::size_t BaseLength() {
  std::size_t n = 0;
  ForEachInWireOrder<M>([&](const auto& f) {
    if (!f.extension) n += FieldSize<std::remove_cvref_t<decltype(f)>>();
  });
  return n;
}

template <class M>
constexpr std::uint8_t CrcExtra() {
  std::uint16_t crc = CrcAccumulate(M::kName, kCrcInit);
  crc = CrcAccumulate(static_cast<std::uint8_t>(' '), crc);
  ForEachInWireOrder<M>([&](const auto& f) {
    using W = WireType<typename std::remove_cvref_t<decltype(f)>::Type>;
    if (f.extension) return;
    crc = CrcAccumulate(W::kName, crc);
    crc = CrcAccumulate(static_cast<std::uint8_t>(' '), crc);
    crc = CrcAccumulate(f.name, crc);
    crc = CrcAccumulate(static_cast<std::uint8_t>(' '), crc);
    if (W::kArray) crc = CrcAccumulate(static_cast<std::uint8_t>(W::kLength), crc);
  });
  return static_cast<std::uint8_t>((crc & 0xFF) ^ (crc >> 8));
}

namespace detail {
template <class T>
using UnsignedOfSize =
    std::conditional_t<sizeof(T) == 1, std::uint8_t,
                       std::conditional_t<sizeof(T) == 2, std::uint16_t,
                                          std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>>;

template <class T>
void PutLittleEndian(T value, std::uint8_t* out) {
  const auto bits = std::bit_cast<UnsignedOfSize<T>>(value);
  for (std::size_t i = 0; i < sizeof(T); ++i) out[i] = static_cast<std::uint8_t>(bits >> (8 * i));
}
template <class T>
T GetLittleEndian(const std::uint8_t* in) {
  UnsignedOfSize<T> bits = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i)
    bits = static_cast<UnsignedOfSize<T>>(bits | (UnsignedOfSize<T>(in[i]) << (8 * i)));
  return std::bit_cast<T>(bits);
}
template <class T>
void PutValue(const T& value, std::uint8_t*& out) {
  if constexpr (WireType<T>::kArray) {
    for (const auto& e : value) PutValue(e, out);
  } else {
    PutLittleEndian(value, out);
    out += sizeof(T);
  }
}
template <class T>
void GetValue(T& value, const std::uint8_t*& in) {
  if constexpr (WireType<T>::kArray) {
    for (auto& e : value) GetValue(e, in);
  } else {
    value = GetLittleEndian<T>(in);
    in += sizeof(T);
  }
}
}  // namespace detail

// The full payload (every extension, no truncation: the frame encoder trims trailing zeros).
template <class M>
std::vector<std::uint8_t> PackPayload(const M& msg) {
  std::vector<std::uint8_t> out(PayloadLength<M>());
  std::uint8_t* cursor = out.data();
  ForEachInWireOrder<M>([&](const auto& f) { detail::PutValue(msg.*(f.member), cursor); });
  return out;
}

// A payload as received: shorter than the full length (trimmed zeros, or a sender without the
// extensions) reads as zero-extended; longer (a newer definition's extensions) is cut.
template <class M>
M UnpackPayload(std::span<const std::uint8_t> payload) {
  std::array<std::uint8_t, PayloadLength<M>()> full{};
  for (std::size_t i = 0; i < payload.size() && i < full.size(); ++i) full[i] = payload[i];
  M msg{};
  const std::uint8_t* cursor = full.data();
  ForEachInWireOrder<M>([&](const auto& f) { detail::GetValue(msg.*(f.member), cursor); });
  return msg;
}

}  // namespace interceptor::mavlink
