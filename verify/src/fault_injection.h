#pragma once
// Private to clearstep::verify, for tests only: a hook that sees every FCL distance result the
// certifier's queries get (meshDistanceFcl, hullDistanceLowerBound) and may change it or throw,
// so tests can make one query fail the way a broken FCL or libccd would (an exception, a NaN)
// and check that the verdict fails closed. Not in any public header; unset (the default) it
// costs one relaxed atomic load per query.

namespace clearstep::detail {

/** Which query a fault hook is called from. */
enum class DistanceQuery { Hull, Mesh };

/** Called with FCL's result distance (m) after each query; may overwrite it or throw. */
using DistanceFaultHook = void (*)(DistanceQuery query, double& min_distance);

/** Sets the hook (nullptr removes it). Set it only while no verification runs. */
void setDistanceFaultHook(DistanceFaultHook hook);

}  // namespace clearstep::detail
