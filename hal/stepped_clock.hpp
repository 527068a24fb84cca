#pragma once
// A device time that moves only when whoever reads the devices moves it: the simulated
// rig in fast pace (sim_devices/sim_clock.hpp), where a run is deterministic and as fast
// as the machine. A haptic backend whose readings move on such a clock offers it in the
// rig's context under kHapticSteppedClockKey (the simulated arm in fast pace); a real
// device never does. Whoever then paces the haptic reads (a haptic calibration, a haptic
// loop that must see every millisecond rather than camera-frame jumps) moves it itself;
// the camera's advances to the next frame go through the follower.
namespace imp {

inline constexpr const char* kHapticSteppedClockKey = "haptic.stepped_clock";

class SteppedClock {
 public:
  // Takes over advanceTo(): moves the time in its own steps with moveTo() and returns once
  // what it drives has caught up.
  class Follower {
   public:
    virtual ~Follower() = default;
    virtual void advance(SteppedClock& clock, double toS) = 0;
  };

  virtual ~SteppedClock() = default;
  // Seconds since the rig's time 0.
  virtual double now() const = 0;
  // Moves time forward (never backwards), through the follower if one is set.
  virtual void advanceTo(double s) = 0;
  // Moves time forward directly: the follower's step.
  virtual void moveTo(double s) = 0;
  // Set before the devices run and cleared after (null: none).
  virtual void setFollower(Follower* follower) = 0;
};

}  // namespace imp
