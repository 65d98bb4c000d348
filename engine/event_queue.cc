#include "engine/event_queue.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace shoal::engine {

const char* ToString(EventKind kind) {
  switch (kind) {
    case EventKind::kDeviceOn: return "device_on";
    case EventKind::kDeviceOff: return "device_off";
    case EventKind::kMirrorOn: return "mirror_on";
    case EventKind::kMirrorOff: return "mirror_off";
    case EventKind::kSetParameter: return "set";
    case EventKind::kInsertBody: return "insert_body";
    case EventKind::kRemoveBody: return "remove_body";
  }
  return "?";
}

EventQueue::EventQueue(std::vector<EventModel> events) : events_(std::move(events)) {
  for (const auto& e : events_) {
    if (!std::isfinite(e.time) || e.time < 0) {
      throw InputError(e.where, "event '" + std::string(ToString(e.kind)) + "' for '" + e.target +
                                    "': time = " + std::to_string(e.time) + " s; must be >= 0");
    }
  }
  std::stable_sort(events_.begin(), events_.end(),
                   [](const EventModel& a, const EventModel& b) { return a.time < b.time; });
}

double EventQueue::next_time() const {
  return empty() ? std::numeric_limits<double>::infinity() : events_[next_].time;
}

std::vector<EventModel> EventQueue::PopDue(double t) {
  std::vector<EventModel> due;
  while (!empty() && events_[next_].time <= t) due.push_back(events_[next_++]);
  return due;
}

}  // namespace shoal::engine
