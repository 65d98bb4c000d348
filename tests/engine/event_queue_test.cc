#include "engine/event_queue.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace shoal::engine {
namespace {

EventModel At(double t, EventKind k, const std::string& target) {
  EventModel e;
  e.time = t;
  e.kind = k;
  e.target = target;
  e.where = {"scenes/x.toml", 12, 3};
  return e;
}

TEST(EventQueue, HandsOutEventsInTimeOrderKeepingSceneOrderForTies) {
  EventQueue q({At(2.0, EventKind::kDeviceOn, "D3"), At(0.5, EventKind::kMirrorOn, "D1"),
                At(2.0, EventKind::kDeviceOff, "D2")});
  EXPECT_EQ(q.next_time(), 0.5);
  EXPECT_TRUE(q.PopDue(0.49).empty());
  auto first = q.PopDue(1.0);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].target, "D1");
  auto second = q.PopDue(2.0);
  ASSERT_EQ(second.size(), 2u);
  EXPECT_EQ(second[0].target, "D3");
  EXPECT_EQ(second[1].target, "D2");
  EXPECT_TRUE(q.empty());
}

TEST(EventQueue, NegativeTimeIsAnInputErrorCitingTheScene) {
  try {
    EventQueue q({At(-1.0, EventKind::kDeviceOn, "D3")});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("scenes/x.toml:12:3:"));
    EXPECT_THAT(e.what(), testing::HasSubstr("'D3'"));
  }
}

}  // namespace
}  // namespace shoal::engine
