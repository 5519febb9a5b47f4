#pragma once
/** @file The self-contained HTML safety report: one file, no external requests.
 *
 * Sections: the verdict banner; the obstacle and plan parameters next to the paper's anchors;
 * a sagittal figure in the style of the paper's Fig. 6/8; clearance over time; CoM and ZMP
 * against the support polygons and the balance margins over time; leg joint angles against
 * their limits; the violations; the 2D-vs-3D cross-validation; the FCL-vs-CGAL counts;
 * provenance; and, when three.js is available, an interactive 3D view of the collision meshes
 * with a time slider. Plots are inline SVG. Every string from the input is HTML-escaped.
 */
#include <clearstep/reports/report_input.h>

#include <string>

namespace clearstep {

/** The report as one HTML document.
 *  @throws std::invalid_argument ("reportToHtml(): ...") when the plan does not fit the model
 *  (robot name, unknown or fixed joint) or an option is not finite and positive. */
std::string reportToHtml(const ReportInput& input);

/** The three.js file the HTML report inlines: `explicit_path` when not empty (returned even if
 *  unreadable, so the report can say which file was missing), else $CLEARSTEP_THREE_JS when
 *  set, else the first readable of: the source tree's reports/third_party/node_modules/three
 *  and node_modules/three (build/three.cjs, then build/three.min.js), then the installed copy
 *  (<datadir>/clearstep/third_party/three.cjs). Empty when none is found. */
std::string findThreeJs(const std::string& explicit_path = {});

}  // namespace clearstep
