#include "model/acc_controller.h"

#include "model/validate.h"

namespace accattack {

AccController::AccController(std::shared_ptr<const CarFollowingLaw> law, ActuatorLimits limits,
                             double sensor_range_m)
    : law_(std::move(law)), limits_(limits), sensor_range_m_(sensor_range_m) {
  limits_.Validate();
  RequirePositive("controller", "sensorRange", sensor_range_m_);
}

}  // namespace accattack
