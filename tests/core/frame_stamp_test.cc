#include "core/frame_stamp.h"

#include <gtest/gtest.h>

#include <vector>

namespace interceptor {
namespace {

TEST(FrameStampTest, ARoundTripKeepsEveryField) {
  std::vector<std::uint8_t> row(640 * 3, 7);
  const FrameStamp s{4000000001u, 123456789012LL, 1800000000123456LL};
  ASSERT_TRUE(WriteFrameStamp(row.data(), row.size(), s));
  const std::optional<FrameStamp> back = ReadFrameStamp(row.data(), row.size());
  ASSERT_TRUE(back);
  EXPECT_EQ(back->sequence, s.sequence);
  EXPECT_EQ(back->t_capture_us, s.t_capture_us);
  EXPECT_EQ(back->t_emitted_us, s.t_emitted_us);
  EXPECT_EQ(row[kFrameStampBytes], 7) << "the stamp stays in its bytes";
}

TEST(FrameStampTest, AFrameWithoutAnIntactStampHasNone) {
  std::vector<std::uint8_t> row(640 * 3, 0);
  EXPECT_FALSE(ReadFrameStamp(row.data(), row.size())) << "a camera's own pixels";
  ASSERT_TRUE(WriteFrameStamp(row.data(), row.size(), {1, 2, 3}));
  row[10] ^= 1;  // one bit of the capture time damaged (a lossy codec)
  EXPECT_FALSE(ReadFrameStamp(row.data(), row.size()));
  std::vector<std::uint8_t> short_row(kFrameStampBytes - 1);
  EXPECT_FALSE(WriteFrameStamp(short_row.data(), short_row.size(), {}));
  EXPECT_FALSE(ReadFrameStamp(short_row.data(), short_row.size()));
}

}  // namespace
}  // namespace interceptor
