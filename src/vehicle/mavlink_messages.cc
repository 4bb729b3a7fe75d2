#include "vehicle/mavlink_messages.h"

#include <array>

namespace interceptor::mavlink {
namespace {

template <class... M>
constexpr std::array<MessageInfo, sizeof...(M)> MakeTable(std::tuple<M...>*) {
  return {MessageInfo{M::kId, M::kName, CrcExtra<M>(), BaseLength<M>(), PayloadLength<M>()}...};
}
constexpr auto kTable = MakeTable(static_cast<KnownMessages*>(nullptr));

}  // namespace

std::optional<MessageInfo> FindMessage(std::uint32_t id) {
  for (const MessageInfo& info : kTable)
    if (info.id == id) return info;
  return std::nullopt;
}

}  // namespace interceptor::mavlink
