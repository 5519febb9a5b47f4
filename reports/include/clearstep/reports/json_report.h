#pragma once
/** @file The verification report as JSON ("clearstep-report/1"): every field of
 * VerificationReport, units in the field names' documentation (report.h). */
#include <clearstep/geometry/atomic_file.h>
#include <clearstep/verify/report.h>

#include <string>

namespace clearstep {

inline constexpr const char* kReportSchema = "clearstep-report/1";

/** The report as JSON text (pretty-printed, doubles in shortest round-trip form). */
std::string reportToJson(const VerificationReport& report);

}  // namespace clearstep
