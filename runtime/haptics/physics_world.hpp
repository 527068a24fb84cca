#pragma once
// The physics of a scene, with Bullet: the tool as one compound rigid body, the real
// objects' counterparts as static bodies, the virtual objects as dynamic ones. The
// physics loop steps it at a fixed rate with the coupling's force and torque on the
// tool; nothing here knows about threads or the device.
#include <Eigen/Geometry>
#include <memory>

#include "hal/result.hpp"
#include "runtime/haptics/scene.hpp"

namespace imp::haptics {

struct BodyState {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // the tool frame (board)
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      // of the tool frame's origin
  Eigen::Vector3d angularVelocity = Eigen::Vector3d::Zero();
};

class PhysicsWorld {
 public:
  static Result<std::unique_ptr<PhysicsWorld>> create(const Scene& scene);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  // The tool at rest at this pose (the handle's, when the loop starts).
  void placeTool(const Eigen::Isometry3d& T_board_tool);
  // One step of `dt` seconds with `force` acting at the tool frame's origin (the
  // coupling point) and `torque` on the tool; board frame.
  void step(double dt, const Eigen::Vector3d& force, const Eigen::Vector3d& torque);

  BodyState tool() const;
  double toolMassKg() const;
  Eigen::Matrix3d toolInertiaWorld() const;
  // How deep the tool reached after the last step, metres (0: no contact or only
  // touching), from Bullet's contact points: into the counterparts of real objects (the
  // desk, the box: what the coupling must hold the tool out of), and into the dynamic
  // virtual objects (which the tool may squeeze against the desk) apart.
  struct Penetration {
    double intoRealM = 0, intoObjectsM = 0;
  };
  Penetration toolPenetration() const;

  int objectCount() const;
  Eigen::Isometry3d objectPose(int index) const;  // the object's frame in the board frame

 private:
  struct Impl;
  explicit PhysicsWorld(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace imp::haptics
