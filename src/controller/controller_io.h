#pragma once
/// @file
/// The data that crosses the boundary between a hopping controller and the
/// plant it drives: one sensor frame in, one current command out.
///
/// The same two structs are filled by the Simbody adapter in src/sim and by
/// the robot's I/O layer, so the controller cannot tell them apart. Sign
/// conventions are those of docs/conventions.md.

namespace hoptune::controller {

/// One sample of the robot's sensors, exactly what the hardware provides.
/// There are no velocities here: rates are estimated inside the controller.
struct SensorReading {
  double t = 0.0;      ///< Time stamp of the sample [s].
  double x = 0.0;      ///< Boom encoder: horizontal hip position in W [m].
  double z = 0.0;      ///< Boom encoder: hip height above the ground [m].
  double phi = 0.0;    ///< Boom encoder: body pitch, nose-up positive [rad].
  double q1 = 0.0;     ///< Hip encoder, positive = hip extension [rad].
  double q2 = 0.0;     ///< Knee encoder, negative = flexed [rad].
  double q3 = 0.0;     ///< Ankle encoder, q3 = q2 in the ideal linkage [rad].
  bool foot_switch = false;  ///< Toe switch, true while the toe is loaded.
};

/// Servovalve input currents, held by the plant until the next sample.
struct CurrentCommand {
  double i1 = 0.0;  ///< Hip servovalve current; positive extends the hip [A].
  double i2 = 0.0;  ///< Knee servovalve current; positive extends the knee [A].
};

}  // namespace hoptune::controller
