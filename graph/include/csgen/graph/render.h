#pragma once
// Pictures (issue 7): SVG drawings of one configuration, of a witness path
// (animated, or as a filmstrip for print) and of the graph (through
// Graphviz), drawn like the paper's figures. Drawing only: coordinates are
// float views, and every label (CF, joint states) is given by the caller
// from the exact or certified classification; nothing here decides anything.

#include <array>
#include <string>
#include <vector>

#include "csgen/kernel/scene.h"

namespace csgen {

using FloatVertices = std::vector<std::array<double, 2>>;  // chain vertices p0..pn

struct StatePicture {
  FloatVertices vertices;
  std::vector<std::string> cf;            // PC names, "v0-e0", ...
  std::vector<std::string> joint_states;  // per joint v1..v(n-1), "+", "0", "--", ... (may be empty)
  std::string title;                      // drawn above, e.g. "state 12 · dimension 1"
  std::vector<std::string> highlight;     // PCs drawn in the highlight colour
};

struct PathPicture {
  std::vector<FloatVertices> frames;  // along the path: the first is the from-state, the last the to-state
  std::vector<std::string> from_cf, to_cf;
  std::vector<std::string> changing_from, changing_to;  // the PCs that change (highlighted)
  std::string title, caption;
};

struct SvgOptions {
  double width = 400;  // the SVG's width in px; labels stay readable down to 300 px
  std::string css_class;  // class attribute of the <svg> element (the report counts them)
};

std::string state_svg(const Scene& scene, const StatePicture& picture, const SvgOptions& options = {});
// The chain moving along the path (SMIL animation, looping, with the start
// and end configurations drawn faintly).
std::string path_animation_svg(const Scene& scene, const PathPicture& path, const SvgOptions& options = {},
                               double seconds = 4);
// `panels` configurations side by side, evenly spread over the frames.
std::string path_filmstrip_svg(const Scene& scene, const PathPicture& path, const SvgOptions& options = {},
                               int panels = 5);

// Runs Graphviz (`engine`: dot, sfdp, neato) on a DOT text and returns the
// SVG. Throws std::runtime_error naming the tool when it is missing or fails.
std::string graphviz_svg(const std::string& dot, const std::string& engine = "dot");

// Text helpers shared by the pictures and the report: XML/HTML escaping,
// and a CF's PC names as "{v0-e0, v1-e1}".
std::string xml_escape(const std::string& text);
std::string cf_text(const std::vector<std::string>& pcs);

// Where a PC sits in a configuration, for drawing: a point, or (e-e) the
// overlap of the link with the edge. Exposed for tests.
struct ContactMark {
  bool line = false;
  std::array<double, 2> p{}, q{};  // q == p for a point contact
};
ContactMark contact_mark(const Scene& scene, const FloatVertices& vertices, const std::string& pc);

}  // namespace csgen
