#pragma once
/** @file The pose of a foot in the sagittal plane. */

namespace clearstep {

/** A foot's ankle position and sole angle in the world's sagittal plane (x forward, z up,
 *  floor at z = 0, x = 0 the initial ankle x of both feet).
 *
 *  Used both for poses and, in FootTrajectory::at(), for their time derivatives (then the
 *  units are m/s^k and rad/s^k). */
struct SagittalPose {
  double x = 0;      ///< ankle x, m, world
  double z = 0;      ///< ankle z, m, world (h_f above the floor when the sole rests on it)
  double alpha = 0;  ///< sole angle to the floor, rad, positive toe-down (clockwise in the x-z
                     ///< view with x to the right)
};

}  // namespace clearstep
