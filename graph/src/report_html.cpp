#include "csgen/graph/report.h"

#include <map>
#include <sstream>
#include <stdexcept>

#include "csgen/graph/render.h"

namespace csgen {
namespace {

std::string esc(const std::string& s) { return xml_escape(s); }

constexpr const char* kStyle = R"(
body { font-family: Helvetica, Arial, sans-serif; margin: 0; color: #1b2631; background: #f7f9fb; }
header { background: #1b2631; color: white; padding: 18px 28px; }
header h1 { margin: 0 0 6px 0; font-size: 22px; }
header p { margin: 0; color: #d5dbe1; }
nav { position: sticky; top: 0; background: white; border-bottom: 1px solid #d5d8dc; padding: 8px 28px; z-index: 2; }
nav a { margin-right: 18px; color: #2e86c1; text-decoration: none; font-weight: bold; }
section { padding: 10px 28px 24px 28px; }
h2 { border-bottom: 2px solid #d5d8dc; padding-bottom: 4px; }
table.summary { border-collapse: collapse; background: white; }
table.summary td { border: 1px solid #d5d8dc; padding: 4px 10px; }
table.summary td:first-child { color: #566573; }
.graph { background: white; border: 1px solid #d5d8dc; overflow: auto; max-height: 80vh; }
.graph svg { max-width: 100%; height: auto; }
.gallery { display: flex; flex-wrap: wrap; gap: 12px; }
figure { background: white; border: 1px solid #d5d8dc; border-radius: 6px; margin: 0; padding: 8px; width: 300px; }
figure:target { outline: 3px solid #1e8449; }
figure svg { width: 300px; height: auto; display: block; }
figcaption { font-size: 12px; line-height: 1.45; }
figcaption .cf { font-weight: bold; font-family: monospace; font-size: 12.5px; }
figcaption a { color: #2e86c1; text-decoration: none; }
details { background: white; border: 1px solid #d5d8dc; border-radius: 6px; margin: 6px 0; padding: 6px 10px; }
summary { cursor: pointer; font-size: 14px; }
details .gallery { margin-top: 8px; }
.muted { color: #808b96; }
)";

// Opens the <details> holding a linked transition (browsers that do not
// expand it on fragment navigation themselves).
constexpr const char* kScript = R"(
function openTarget() {
  var id = decodeURIComponent(location.hash.slice(1)); if (!id) return;
  var el = document.getElementById(id); if (!el) return;
  for (var p = el.parentElement; p; p = p.parentElement) if (p.tagName === 'DETAILS') p.open = true;
  el.scrollIntoView();
}
window.addEventListener('hashchange', openTarget); window.addEventListener('load', openTarget);
)";

std::string state_card(const GraphView& g, const StateView& s, const std::vector<const TransitionView*>& out,
                       const std::vector<const TransitionView*>& in) {
  std::ostringstream o;
  SvgOptions opt;
  opt.width = 300;
  opt.css_class = "state-picture";
  o << "<figure id=\"state-" << s.id << "\">" << state_svg(g.scene, state_picture(s), opt) << "<figcaption>";
  o << "<span class=\"cf\">" << esc(cf_text(s.cf)) << "</span><br>state " << s.id << (s.seed ? " · <b>seed</b>" : "")
    << " · dimension " << s.dimension << " · " << s.cf.size() << " PC" << (s.cf.size() == 1 ? "" : "s") << "<br>";
  if (!s.joint_states.empty()) {
    o << "joints:";
    for (std::size_t j = 0; j < s.joint_states.size(); ++j) o << " v" << j + 1 << " " << esc(s.joint_states[j]);
    o << "<br>";
  }
  o << "<span class=\"muted\">certificate: " << esc(s.certificate) << "</span><br>";
  if (s.representatives > 1) {
    // One CF may stand for several regions: its representatives, grouped by
    // certified CF-compliant joins (groups no join connects may still be one).
    const std::size_t regions = s.regions.empty() ? std::size_t(s.representatives) : s.regions.size();
    o << s.representatives << " representatives in " << regions << " region" << (regions == 1 ? "" : "s");
    if (!s.regions.empty() && regions < std::size_t(s.representatives)) {
      o << ":";
      for (const auto& g : s.regions) {
        o << " {";
        for (std::size_t m = 0; m < g.size(); ++m) o << (m ? ", " : "") << g[m];
        o << "}";
      }
    }
    o << "<br>";
  }
  auto links = [&](const char* label, const std::vector<const TransitionView*>& ts, bool outgoing) {
    if (ts.empty()) return;
    o << label << " (" << ts.size() << "):";
    for (const TransitionView* t : ts) {
      const int other = outgoing ? t->to : t->from;
      o << " <a href=\"#transition-" << t->id << "\" title=\"" << esc(t->motion) << "\">" << (outgoing ? "→" : "←") << other
        << "</a>";
    }
    o << "<br>";
  };
  links("to", out, true);
  links("from", in, false);
  o << "</figcaption></figure>\n";
  return o.str();
}

std::string transition_card(const GraphView& g, const TransitionView& t) {
  std::ostringstream o;
  SvgOptions opt;
  opt.width = 300;
  opt.css_class = "transition-picture";
  PathPicture p = path_picture(g, t);
  p.title.clear();  // the caption below says it
  p.caption.clear();
  std::string cats;
  for (int c : t.categories) cats += (cats.empty() ? "" : ", ") + std::to_string(c);
  o << "<figure id=\"transition-" << t.id << "\">" << path_animation_svg(g.scene, p, opt) << "<figcaption>";
  o << "<b>transition " << t.id << "</b>: <a href=\"#state-" << t.from << "\">state " << t.from << "</a> → <a href=\"#state-"
    << t.to << "\">state " << t.to << "</a><br>" << esc(t.kind) << (cats.empty() ? "" : " · category " + cats)
    << (t.certified ? "" : " · <b>uncertified</b>") << "<br><span class=\"cf\">" << esc(t.motion) << "</span><br>"
    << "<span class=\"muted\">witness: " << t.segments << " segment" << (t.segments == 1 ? "" : "s") << ", " << t.pieces
    << " certified pieces · found by " << esc(t.variant) << "</span>";
  o << "</figcaption></figure>\n";
  return o.str();
}

}  // namespace

ReportResult report_html(const GraphView& g, const ReportOptions& options) {
  auto progress = [&](const std::string& line) {
    if (options.progress) options.progress(line);
  };
  ReportResult result;
  std::vector<std::vector<const TransitionView*>> out(g.states.size()), in(g.states.size());
  for (const auto& t : g.transitions) {
    out[std::size_t(t.from)].push_back(&t);
    in[std::size_t(t.to)].push_back(&t);
  }
  const std::string title = g.scene.name.empty() ? g.path : g.scene.name;
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>csgen report: " << esc(title)
    << "</title><style>" << kStyle << "</style><script>" << kScript << "</script></head><body>\n";
  o << "<header><h1>Contact state graph: " << esc(title) << "</h1><p>" << g.states.size() << " contact states, "
    << g.transitions.size() << " transitions · " << esc(g.mode.empty() ? "certified" : g.mode) << " · from "
    << esc(g.path) << " · polygon A with " << g.scene.polygon.size() << " vertices, chain B with " << g.scene.chain.links()
    << " link" << (g.scene.chain.links() == 1 ? "" : "s") << "</p></header>\n";
  o << "<nav><a href=\"#summary\">Summary</a><a href=\"#graph\">Graph</a><a href=\"#states\">States</a>"
       "<a href=\"#transitions\">Transitions</a></nav>\n";

  // Summary.
  o << "<section id=\"summary\"><h2>Summary</h2>";
  if (!g.scene.description.empty()) o << "<p>" << esc(g.scene.description) << "</p>";
  o << "<table class=\"summary\">";
  for (const auto& [label, value] : g.stats) o << "<tr><td>" << esc(label) << "</td><td>" << esc(value) << "</td></tr>";
  o << "</table><p class=\"muted\">Counts are defined in docs/statistics.md. Every state and transition shown is "
    << (g.mode == "float-only" ? "a floating-point result, <b>not certified</b>."
                               : "certified; <code>csgen verify</code> re-checks them independently, and with them what this page "
                                 "shows of them (float views, labels, drawn paths, motions, seed flags, the counts of states and "
                                 "transitions). The search counters, times and the variant that found a motion are the "
                                 "generator's own account.")
    << " Pictures are float views of the certified configurations; PCs are marked in amber (dots: point contacts, "
       "bands: line contacts), joint states are written at the joints.</p></section>\n";

  // The graph picture.
  o << "<section id=\"graph\"><h2>Graph</h2>";
  if (options.graph_picture) {
    const std::string engine = graph_engine(g, options.engine);
    progress("laying out the graph with Graphviz " + engine);
    try {
      o << "<div class=\"graph\">" << graphviz_svg(graph_view_dot(g, engine), engine) << "</div>";
      o << "<p class=\"muted\">Boxes are states coloured by cardinality (the seed drawn double); blue solid edges are "
           "arrivals, orange dashed ones departures, purple two-headed edges a transition and its opposite (filled "
           "head: arrival, open head: departure). Click a state or an edge to jump to it.</p>";
    } catch (const std::runtime_error& e) {
      result.graph_note = e.what();
      o << "<p class=\"muted\">No graph picture: " << esc(e.what()) << "</p>";
    }
  } else {
    result.graph_note = "the graph picture was not requested";
    o << "<p class=\"muted\">(graph picture not requested)</p>";
  }
  o << "</section>\n";

  // States.
  progress("drawing " + std::to_string(g.states.size()) + " states");
  o << "<section id=\"states\"><h2>States</h2>";
  std::map<std::size_t, std::vector<const StateView*>> by_card;
  for (const auto& s : g.states) by_card[s.cf.size()].push_back(&s);
  for (const auto& [card, states] : by_card) {
    o << "<h3>" << states.size() << " state" << (states.size() == 1 ? "" : "s") << " with " << card << " PC"
      << (card == 1 ? "" : "s") << "</h3><div class=\"gallery\">\n";
    for (const StateView* s : states) o << state_card(g, *s, out[std::size_t(s->id)], in[std::size_t(s->id)]);
    o << "</div>\n";
  }
  o << "</section>\n";

  // Transitions, grouped by the state they leave.
  progress("animating " + std::to_string(g.transitions.size()) + " transitions");
  o << "<section id=\"transitions\"><h2>Transitions</h2><p class=\"muted\">Grouped by the state they leave; open a group "
       "to watch its witness paths (the faint grey chain is where the path starts, the faint green one where it "
       "arrives; the changing contacts are marked at both ends).</p>\n";
  for (const auto& s : g.states) {
    const auto& ts = out[std::size_t(s.id)];
    if (ts.empty()) continue;
    o << "<details id=\"from-" << s.id << "\"><summary>from state " << s.id << " <span class=\"cf\">"
      << esc(cf_text(s.cf)) << "</span>: " << ts.size() << " transition" << (ts.size() == 1 ? "" : "s")
      << "</summary><div class=\"gallery\">\n";
    for (const TransitionView* t : ts) o << transition_card(g, *t);
    o << "</div></details>\n";
  }
  o << "</section>\n<footer style=\"padding: 12px 28px; color: #808b96\">Generated by csgen report.</footer></body></html>\n";
  result.html = o.str();
  return result;
}

}  // namespace csgen
