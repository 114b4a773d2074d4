#include "graph_file.h"

#include "model.h"
#include "reader.h"

#include "csgen/kernel/input_error.h"
#include "csgen/kernel/scene_io.h"

namespace csgen::proofs {

using json = nlohmann::json;

namespace {


// A state certificate (exact configuration or Krawczyk box) into s.
void read_certificate(const Reader& r, const json& c, const std::string& cp, FileState& s, const Limits& limits) {
  const std::string kind = r.string(r.member(c, "kind", cp), cp + ".kind");
  if (kind == "exact") {
    s.exact = true;
    const json& vs = r.array(r.member(c, "vertices", cp), cp + ".vertices", r.variables / 2);
    if (vs.size() != r.variables / 2) r.fail(cp + ".vertices", "expected " + std::to_string(r.variables / 2) + " vertices");
    for (std::size_t v = 0; v < vs.size(); ++v) {
      std::vector<Rational> xy = r.numbers(vs[v], cp + ".vertices[" + std::to_string(v) + "]", 2);
      s.vertices.push_back(xy[0]);
      s.vertices.push_back(xy[1]);
    }
  } else if (kind == "box") {
    const json& sys = r.array(r.member(c, "system", cp), cp + ".system", r.variables);
    for (std::size_t e = 0; e < sys.size(); ++e) {
      const std::string ep = cp + ".system[" + std::to_string(e) + "]";
      s.system.push_back(r.poly(r.member(sys[e], "terms", ep), ep + ".terms"));
    }
    const json& sl = r.array(r.member(c, "slices", cp), cp + ".slices", limits.max_slices);
    for (std::size_t e = 0; e < sl.size(); ++e) {
      const std::string ep = cp + ".slices[" + std::to_string(e) + "]";
      s.slices.push_back(r.poly(r.member(sl[e], "terms", ep), ep + ".terms"));
    }
    s.box = r.box(r.member(c, "box", cp), cp + ".box");
    s.centre = r.numbers(r.member(c, "centre", cp), cp + ".centre", r.variables);
  } else {
    r.fail(cp + ".kind", "expected \"exact\" or \"box\"");
  }
}

// Drawn configurations: [[x0, y0, x1, ...], ...].
std::vector<std::vector<Rational>> read_samples(const Reader& r, const json& j, const std::string& place) {
  const json& list = r.array(j, place, r.limits.max_samples);
  std::vector<std::vector<Rational>> out;
  for (std::size_t k = 0; k < list.size(); ++k) out.push_back(r.numbers(list[k], place + "[" + std::to_string(k) + "]", r.variables));
  return out;
}

std::vector<std::string> read_strings(const Reader& r, const json& j, const std::string& place, std::size_t count) {
  const json& list = r.array(j, place, count);
  if (list.size() != count) r.fail(place, "expected " + std::to_string(count) + " entries, found " + std::to_string(list.size()));
  std::vector<std::string> out;
  for (std::size_t k = 0; k < list.size(); ++k) out.push_back(r.string(list[k], place + "[" + std::to_string(k) + "]"));
  return out;
}

// The certificate's copies of the CF and the dimension, and (`sj`: the
// state's or representative's object) the float view.
void read_views(const Reader& r, const json& sj, const json& cert, const std::string& place, const Scene& scene, StateViews& v) {
  if (const json* vs = r.optional_member(sj, "vertices")) {
    const json& points = r.array(*vs, place + ".vertices", r.variables / 2);
    if (points.size() != r.variables / 2) r.fail(place + ".vertices", "expected " + std::to_string(r.variables / 2) + " chain vertices");
    std::vector<Rational> flat;
    for (std::size_t k = 0; k < points.size(); ++k) {
      std::vector<Rational> xy = r.numbers(points[k], place + ".vertices[" + std::to_string(k) + "]", 2);
      flat.push_back(std::move(xy[0]));
      flat.push_back(std::move(xy[1]));
    }
    v.vertices = std::move(flat);
  }
  const std::string cp = place + ".certificate";
  if (const json* cf = r.optional_member(cert, "cf")) v.certificate_cf = r.cf(*cf, cp + ".cf", scene);
  if (const json* d = r.optional_member(cert, "dimension")) v.certificate_dimension = int(r.integer(*d, cp + ".dimension", 0, long(r.variables)));
}

// A witness path (a transition's or a join's certificate) at `cp`.
FileWitness read_witness(const Reader& r, const json& cert, const std::string& cp, const Scene& scene) {
  FileWitness w;
  const json& segs = r.array(r.member(cert, "segments", cp), cp + ".segments", r.limits.max_segments);
  w.segments.reserve(segs.size());  // (a reallocation would copy the pieces)
  for (std::size_t k = 0; k < segs.size(); ++k) {
    const std::string sp = cp + ".segments[" + std::to_string(k) + "]";
    const json& sj = segs[k];
    FileSegment s;
    s.holds = r.cf(r.member(sj, "holds", sp), sp + ".holds", scene);
    if (const json* e = r.optional_member(sj, "end_cf")) {
      s.end_cf = r.cf(*e, sp + ".end_cf", scene);
      const std::string side = r.string(r.member(sj, "end_side", sp), sp + ".end_side");
      if (side != "s=1" && side != "s=0") r.fail(sp + ".end_side", "expected \"s=1\" or \"s=0\"");
      s.end_side = side == "s=1" ? 1 : -1;
    }
    const json& rows = r.array(r.member(sj, "rows", sp), sp + ".rows", r.variables);
    // With "rows_continue", a row that gives no p0 starts where the previous
    // segment's row at the same place ends (p0 = its p1).
    const json* cont = r.optional_member(sj, "rows_continue");
    const bool continues = cont && r.boolean(*cont, sp + ".rows_continue");
    if (continues && (k == 0 || w.segments[k - 1].rows.size() != rows.size()))
      r.fail(sp + ".rows_continue", "no previous segment with as many rows to continue");
    const FileSegment* previous = continues ? &w.segments[k - 1] : nullptr;
    for (std::size_t w = 0; w < rows.size(); ++w) {
      const std::string rp = sp + ".rows[" + std::to_string(w) + "]";
      // A link's length equation may be given by the link alone
      // ("link": k, no polynomial): the checker writes it from the scene.
      if (const json* link = r.optional_member(rows[w], "link")) {
        const long k = r.integer(*link, rp + ".link", 0, long(scene.chain.links()) - 1);
        if (r.optional_member(rows[w], "p0") || r.optional_member(rows[w], "p1")) r.fail(rp, "a length row gives its link or its polynomial, not both");
        Poly length = link_length_equation(scene, int(k));
        s.rows.push_back({length, length});
        continue;
      }
      // A row constant in s may give p0 only (p1 = p0).
      const json* given = r.optional_member(rows[w], "p0");
      if (!given && !continues) r.member(rows[w], "p0", rp);  // (fails: names the missing member)
      Poly p0 = given ? r.poly(*given, rp + ".p0") : previous->rows[w].p1;
      const json* p1 = r.optional_member(rows[w], "p1");
      Poly q1 = p1 ? r.poly(*p1, rp + ".p1") : p0;
      s.rows.push_back({std::move(p0), std::move(q1)});
    }
    const json& pieces = r.array(r.member(sj, "pieces", sp), sp + ".pieces", r.limits.max_pieces);
    s.pieces.reserve(pieces.size());
    for (std::size_t p = 0; p < pieces.size(); ++p) {
      const std::string pp = sp + ".pieces[" + std::to_string(p) + "]";
      const json& pj = pieces[p];
      FilePiece piece;
      std::vector<Rational> s01 = r.numbers(r.member(pj, "s", pp), pp + ".s", 2);
      piece.tube.s_lo = s01[0];
      piece.tube.s_hi = s01[1];
      piece.tube.c = r.numbers(r.member(pj, "centre", pp), pp + ".centre", r.variables);
      piece.tube.t = r.numbers(r.member(pj, "tangent", pp), pp + ".tangent", r.variables);
      piece.tube.r = r.numbers(r.member(pj, "radius", pp), pp + ".radius", r.variables);
      if (const json* k = r.optional_member(pj, "image")) piece.image = r.box(*k, pp + ".image");
      if (const json* v = r.optional_member(pj, "velocity")) piece.velocity = r.box(*v, pp + ".velocity");
      if (const json* b = r.optional_member(pj, "precision_bits")) {
        piece.precision_bits = int(r.integer(*b, pp + ".precision_bits", 53, r.limits.max_precision_bits));
      }
      s.pieces.push_back(std::move(piece));
    }
    s.end_tightened = r.boolean(r.member(sj, "end_tightened", sp), sp + ".end_tightened");
    if (s.end_tightened) s.end_centre = r.numbers(r.member(sj, "end_centre", sp), sp + ".end_centre", r.variables);
    // A tightened end's box may be given as its centre +- "end_radius".
    const json* radius = r.optional_member(sj, "end_radius");
    if (radius && !s.end_tightened) r.fail(sp + ".end_radius", "only a tightened end has a radius");
    if (radius) {
      if (r.optional_member(sj, "end_box")) r.fail(sp, "gives both end_box and end_radius");
      const Rational e = r.number(*radius, sp + ".end_radius");
      if (!(e > 0)) r.fail(sp + ".end_radius", "not positive");
      for (const Rational& c : s.end_centre) {
        s.end_box.lo.push_back(c - e);
        s.end_box.hi.push_back(c + e);
      }
    } else {
      s.end_box = r.box(r.member(sj, "end_box", sp), sp + ".end_box");
    }
    w.segments.push_back(std::move(s));
  }
  const std::string ep = cp + ".endpoint";
  const json& e = r.member(cert, "endpoint", cp);
  w.endpoint_tightened = r.boolean(r.member(e, "tightened", ep), ep + ".tightened");
  if (const json* b = w.endpoint_tightened ? &r.member(e, "box", ep) : r.optional_member(e, "box")) w.endpoint = r.box(*b, ep + ".box");
  if (w.endpoint_tightened) w.endpoint_centre = r.numbers(r.member(e, "centre", ep), ep + ".centre", r.variables);
  return w;
}

Scene header_scene(const json& root, const std::string& path) {
  if (!root.is_object()) throw InputError(path, "", "expected a JSON object");
  auto f = root.find("format");
  if (f == root.end() || !f->is_string() || f->get<std::string>() != "csgen-graph/1") {
    throw InputError(path, "format", "not a csgen-graph/1 file");
  }
  auto s = root.find("scene");
  if (s == root.end()) throw InputError(path, "", "missing \"scene\"");
  return scene_from_json(*s, path, "scene");
}
}  // namespace

GraphFile::GraphFile(const std::string& path, const Limits& limits)
    : GraphFile(read_json_file_exact(path), path, limits) {}

GraphFile::GraphFile(nlohmann::json root, const std::string& path, const Limits& limits)
    : path_(path), limits_(limits), root_(std::move(root)), scene_(header_scene(root_, path)) {
  read_states(root_);
  Reader r{path_, limits_, 2 * (scene_.chain.links() + 1)};
  r.array(r.member(root_, "transitions", ""), "transitions", limits_.max_transitions);
  transitions_json_ = &root_.at("transitions");
  if (const json* st = r.optional_member(root_, "stats")) read_stats(r, *st);
}

GraphFile::GraphFile(const nlohmann::json& header, const std::string& path, const Limits& limits, Streamed)
    : path_(path), limits_(limits), scene_(header_scene(header, path)) {
  read_states(header);
}

bool GraphFile::header_complete(const nlohmann::json& before) {
  return before.is_object() && before.contains("format") && before.contains("scene") && before.contains("states");
}

void GraphFile::finish_stream(const nlohmann::json& root, std::size_t transitions) {
  Reader r{path_, limits_, 2 * (scene_.chain.links() + 1)};
  streamed_transitions_ = transitions;
  if (const json* st = r.optional_member(root, "stats")) read_stats(r, *st);
}

void GraphFile::read_states(const nlohmann::json& root) {
  Reader r{path_, limits_, 2 * (scene_.chain.links() + 1)};
  const json& states = r.array(r.member(root, "states", ""), "states", limits_.max_states);
  for (std::size_t i = 0; i < states.size(); ++i) {
    const std::string place = "states[" + std::to_string(i) + "]";
    const json& sj = states[i];
    FileState s;
    s.id = int(r.integer(r.member(sj, "id", place), place + ".id", 0, long(limits_.max_states)));
    s.cf = r.cf(r.member(sj, "cf", place), place + ".cf", scene_);
    s.dimension = int(r.integer(r.member(sj, "dimension", place), place + ".dimension", 0, long(r.variables)));
    read_certificate(r, r.member(sj, "certificate", place), place + ".certificate", s, limits_);
    read_views(r, sj, sj["certificate"], place, scene_, s.views);
    if (const json* seed = r.optional_member(sj, "seed")) s.views.seed = r.boolean(*seed, place + ".seed");
    const std::size_t n = scene_.chain.links();
    if (const json* js = r.optional_member(sj, "joint_states")) s.views.joint_states = read_strings(r, *js, place + ".joint_states", n - 1);
    if (const json* bl = r.optional_member(sj, "b_vertex_labels")) s.views.b_labels = read_strings(r, *bl, place + ".b_vertex_labels", n + 1);
    if (const json* reps = r.optional_member(sj, "representatives")) {
      const json& rs = r.array(*reps, place + ".representatives", limits_.max_representatives);
      for (std::size_t k = 0; k < rs.size(); ++k) {
        const std::string rp = place + ".representatives[" + std::to_string(k) + "]";
        FileState rep;
        rep.id = s.id;
        rep.cf = s.cf;
        rep.dimension = s.dimension;
        read_certificate(r, r.member(rs[k], "certificate", rp), rp + ".certificate", rep, limits_);
        read_views(r, rs[k], rs[k]["certificate"], rp, scene_, rep.views);
        s.representatives.push_back(std::move(rep));
      }
    }
    const long reps = long(s.representatives.size()) + 1;
    if (const json* rg = r.optional_member(sj, "regions")) {
      const json& groups = r.array(*rg, place + ".regions", std::size_t(reps));
      for (std::size_t g = 0; g < groups.size(); ++g) {
        const std::string gp = place + ".regions[" + std::to_string(g) + "]";
        const json& members = r.array(groups[g], gp, std::size_t(reps));
        std::vector<int> group;
        for (std::size_t m = 0; m < members.size(); ++m)
          group.push_back(int(r.integer(members[m], gp + "[" + std::to_string(m) + "]", 0, reps - 1)));
        s.regions.push_back(std::move(group));
      }
    }
    if (const json* js = r.optional_member(sj, "joins")) {
      const json& joins = r.array(*js, place + ".joins", limits_.max_representatives);
      for (std::size_t k = 0; k < joins.size(); ++k) {
        const std::string jp = place + ".joins[" + std::to_string(k) + "]";
        FileJoin j;
        j.from = int(r.integer(r.member(joins[k], "from", jp), jp + ".from", 0, reps - 1));
        j.to = int(r.integer(r.member(joins[k], "to", jp), jp + ".to", 0, reps - 1));
        j.witness = read_witness(r, r.member(joins[k], "certificate", jp), jp + ".certificate", scene_);
        if (const json* sm = r.optional_member(joins[k], "samples")) j.samples = read_samples(r, *sm, jp + ".samples");
        s.joins.push_back(std::move(j));
      }
    }
    states_.push_back(std::move(s));
  }
}

void GraphFile::read_stats(const Reader& r, const json& st) {
  if (!st.is_object()) r.fail("stats", "expected an object");
  const long most = long(std::max(limits_.max_states, limits_.max_transitions));
  if (const json* n = r.optional_member(st, "states")) stats_.states = r.integer(*n, "stats.states", 0, most);
  if (const json* n = r.optional_member(st, "transitions")) stats_.transitions = r.integer(*n, "stats.transitions", 0, most);
  if (const json* by = r.optional_member(st, "states_by_cardinality")) {
    if (!by->is_object()) r.fail("stats.states_by_cardinality", "expected an object");
    std::map<int, long> counts;
    for (const auto& [key, value] : by->items()) {
      const std::string place = "stats.states_by_cardinality." + key.substr(0, 20);
      if (key.empty() || key.size() > 2 || key.find_first_not_of("0123456789") != std::string::npos) r.fail(place, "expected a cardinality");
      counts[std::stoi(key)] = r.integer(value, place, 0, most);
    }
    stats_.states_by_cardinality = std::move(counts);
  }
  if (const json* seeds = r.optional_member(st, "seeds")) {
    const json& list = r.array(*seeds, "stats.seeds", limits_.max_states);
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::string place = "stats.seeds[" + std::to_string(k) + "]";
      const json* automatic = r.optional_member(list[k], "automatic");
      const json* certified = r.optional_member(list[k], "certified");
      if (!automatic || !certified || !r.boolean(*automatic, place + ".automatic") || !r.boolean(*certified, place + ".certified")) continue;
      // (The generator writes a seed's CF as one string, "{v0-e0, v1-e1}".)
      stats_.automatic_seeds.insert(r.cf_text(r.member(list[k], "cf", place), place + ".cf", scene_));
    }
  }
}

FileTransition GraphFile::take_transition(std::size_t i) {
  FileTransition t = convert_transition((*transitions_json_)[i], i);
  (*transitions_json_)[i] = nullptr;  // frees this transition's subtree only
  return t;
}

FileTransition GraphFile::convert_transition(const json& tj, std::size_t i) const {
  Reader r{path_, limits_, 2 * (scene_.chain.links() + 1)};
  const std::string place = "transitions[" + std::to_string(i) + "]";
  FileTransition t;
  const long states = long(states_.size());
  t.id = int(r.integer(r.member(tj, "id", place), place + ".id", 0, long(limits_.max_transitions)));
  t.from = int(r.integer(r.member(tj, "from", place), place + ".from", 0, states - 1));
  t.to = int(r.integer(r.member(tj, "to", place), place + ".to", 0, states - 1));
  t.kind = r.string(r.member(tj, "kind", place), place + ".kind");
  if (t.kind != "arrival" && t.kind != "departure") {
    r.fail(place + ".kind", "expected \"arrival\" or \"departure\", got \"" + t.kind.substr(0, 40) + "\"");
  }
  t.certified = r.boolean(r.member(tj, "certified", place), place + ".certified");
  if (const json* c = r.optional_member(tj, "categories")) {
    const json& list = r.array(*c, place + ".categories", 64);
    std::vector<int> cats;
    for (std::size_t k = 0; k < list.size(); ++k) cats.push_back(int(r.integer(list[k], place + ".categories[" + std::to_string(k) + "]", 0, 64)));
    t.categories = std::move(cats);
  }
  if (const json* m = r.optional_member(tj, "motion")) t.motion = r.string(*m, place + ".motion");
  if (const json* sm = r.optional_member(tj, "samples")) t.samples = read_samples(r, *sm, place + ".samples");
  const json& ch = r.array(r.member(tj, "changes", place), place + ".changes", 64);
  for (std::size_t k = 0; k < ch.size(); ++k) {
    const std::string cp = place + ".changes[" + std::to_string(k) + "]";
    FileChange c;
    c.action = r.string(r.member(ch[k], "action", cp), cp + ".action");
    auto pc = [&](const char* key) {
      const std::string text = r.string(r.member(ch[k], key, cp), cp + "." + key);
      std::optional<Pc> p = parse_pc(text, scene_);
      if (!p) r.fail(cp + "." + key, "not a PC of this scene: \"" + text + "\"");
      return *p;
    };
    c.from = pc("from");
    if (c.action == "change") {
      c.to = pc("to");
      c.category = int(r.integer(r.member(ch[k], "category", cp), cp + ".category", 1, 8));
    } else if (c.action != "keep" && c.action != "remove") {
      r.fail(cp + ".action", "expected keep, change or remove");
    }
    t.changes.push_back(c);
  }
  if (const json* fr = r.optional_member(tj, "from_representative"))
    t.from_representative = int(r.integer(*fr, place + ".from_representative", -1, long(limits_.max_representatives)));
  if (const json* fr = r.optional_member(tj, "from_region"))
    t.from_region = int(r.integer(*fr, place + ".from_region", 0, long(limits_.max_representatives)));
  if (const json* tr = r.optional_member(tj, "to_region"))
    t.to_region = int(r.integer(*tr, place + ".to_region", 0, long(limits_.max_representatives)));
  if (const json* rev = r.optional_member(tj, "reverse_of")) {
    t.reverse_of = int(r.integer(*rev, place + ".reverse_of", 0, long(limits_.max_transitions) - 1));
    if (r.optional_member(tj, "certificate")) r.fail(place + ".certificate", "a transition certified as another's reverse has no witness of its own");
    return t;
  }
  const json* cert = r.optional_member(tj, "certificate");
  if (!cert) return t;  // uncertified: the checker reports it
  t.witness = read_witness(r, *cert, place + ".certificate", scene_);
  return t;
}

}  // namespace csgen::proofs
