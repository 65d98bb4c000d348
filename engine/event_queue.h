#pragma once
/// Scheduled events of a run: a device switched on or off, the mirror switched on or off, a
/// parameter changed (k2, alpha, ...), a body inserted or removed. The queue hands them out in
/// time order (ties in scene order), so runs are reproducible.

#include <string>
#include <vector>

#include "common/error.h"

namespace shoal::engine {

enum class EventKind {
  kDeviceOn,      ///< `target` = device name: starts ticking (self-calibrates first if asked)
  kDeviceOff,     ///< `target` = device name: stops emitting and ticking
  kMirrorOn,      ///< `target` = device name: switches its electrical-mirror behaviour on
  kMirrorOff,     ///< `target` = device name: back to an ordinary oscillator
  kSetParameter,  ///< `target` = device name, `parameter` = name, `value`
  kInsertBody,    ///< `target` = body name (declared in the scene with `inserted = false`)
  kRemoveBody,    ///< `target` = body name
};

/// "device_on", "device_off", "mirror_on", "mirror_off", "set", "insert_body", "remove_body".
const char* ToString(EventKind kind);

/// One scheduled event.
struct EventModel {
  double time = 0.0;  ///< [s]
  EventKind kind = EventKind::kDeviceOn;
  std::string target;     ///< device or body name
  std::string parameter;  ///< kSetParameter only
  double value = 0.0;     ///< kSetParameter only
  SourceLocation where;   ///< scene location (for error messages)
};

/// Events in time order; `PopDue` consumes them.
class EventQueue {
 public:
  /// Sorts `events` by time, keeping the given order among equal times. Throws InputError
  /// (citing the event's location) for a negative or non-finite time.
  explicit EventQueue(std::vector<EventModel> events);
  /// Time of the next event, or +infinity when none remain.
  double next_time() const;
  /// Removes and returns every event with time <= `t`, in order.
  std::vector<EventModel> PopDue(double t);
  bool empty() const { return next_ >= events_.size(); }

 private:
  std::vector<EventModel> events_;
  size_t next_ = 0;
};

}  // namespace shoal::engine
