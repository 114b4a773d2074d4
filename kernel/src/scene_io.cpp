#include "csgen/kernel/scene_io.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <functional>
#include <iterator>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include "csgen/kernel/file_text.h"
#include "csgen/kernel/input_error.h"

namespace csgen {
namespace {

using json = nlohmann::json;

// Builds a json DOM; float literals become strings with their exact text.
class ExactDomBuilder : public nlohmann::json_sax<json> {
 public:
  // `where` names a byte position of the text as "line L, column C".
  using Where = std::function<std::string(std::size_t)>;
  ExactDomBuilder(std::string file, Where where, const JsonLimits& limits, const std::vector<std::string>& count_only,
                  const JsonArrayStream* stream = nullptr)
      : file_(std::move(file)), where_(std::move(where)), limits_(limits), count_only_(count_only), stream_(stream) {}

  json take() { return std::move(root_); }

  bool null() override { return value(json(nullptr)); }
  bool boolean(bool b) override { return value(json(b)); }
  bool number_integer(number_integer_t v) override { return value(json(v)); }
  bool number_unsigned(number_unsigned_t v) override { return value(json(v)); }
  bool number_float(number_float_t, const string_t& s) override { return value(json(s)); }
  bool string(string_t& s) override { return value(json(std::move(s))); }
  bool binary(binary_t&) override { return fail_here("binary values are not accepted"); }

  bool start_object(std::size_t) override {
    stream_next_ = false;
    return counting_open() || open(json::object());
  }
  bool end_object() override { return counting_close() || close(); }
  bool start_array(std::size_t) override {
    if (counting_open()) return true;
    const bool streamed = std::exchange(stream_next_, false);
    open(json::array());
    if (streamed) {
      stream_array_ = stack_.back();
      stream_->opened(root_);
    }
    return true;
  }
  bool end_array() override { return counting_close() || close(); }

  bool key(string_t& k) override {
    if (counting_depth_ > 0) return true;
    count_next_ = std::find(count_only_.begin(), count_only_.end(), k) != count_only_.end();
    stream_next_ = stream_ && stack_.size() == 1 && k == stream_->key;
    json* top = stack_.back();
    if (top->contains(k)) return fail_here("duplicate key \"" + k + "\"");
    key_ = std::move(k);
    return true;
  }

  bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception& ex) override {
    std::string msg = ex.what();
    // nlohmann's message starts with "[json.exception.parse_error.101] parse error at line ..."
    auto colon = msg.find(": ");
    throw InputError(file_, where_(position), "invalid JSON: " + (colon == std::string::npos ? msg : msg.substr(colon + 2)));
  }

 private:
  bool fail_here(const std::string& problem) { throw InputError(file_, "", problem); }

  json* insert(json v) {
    if (stack_.empty()) {
      root_ = std::move(v);
      return &root_;
    }
    json* top = stack_.back();
    if (top->is_array()) {
      top->push_back(std::move(v));
      return &top->back();
    }
    json& slot = (*top)[key_];
    slot = std::move(v);
    return &slot;
  }

  bool value(json v) {
    if (counting_depth_ > 0) {
      if (counting_depth_ == 1) ++counted_;
      return true;
    }
    count_next_ = false;
    stream_next_ = false;
    insert(std::move(v));
    hand_on_element();
    return true;
  }

  // A complete element of the streamed array leaves the DOM for the
  // caller; when the array closes, its place holds the element count.
  void hand_on_element() {
    if (!stream_array_ || stack_.back() != stream_array_ || stream_array_->empty()) return;
    json element = std::move(stream_array_->back());
    stream_array_->clear();
    if (stream_->element(std::move(element), streamed_++) && on_release_) on_release_();
  }

 public:
  // Called when the caller has dropped a streamed element (its text is no
  // longer held: TextIStream::release).
  std::function<void()> on_release_;

 private:

  // Inside a counted container only its direct elements are counted; true
  // when the event was taken here.
  bool counting_open() {
    if (counting_depth_ > 0) {
      if (counting_depth_ == 1) ++counted_;
      ++counting_depth_;
      if (counting_depth_ + stack_.size() > limits_.max_depth) {
        fail_here("JSON nesting deeper than " + std::to_string(limits_.max_depth) + " levels");
      }
      return true;
    }
    if (!count_next_) return false;
    count_next_ = false;
    counting_depth_ = 1;
    counted_ = 0;
    return true;
  }
  bool counting_close() {
    if (counting_depth_ == 0) return false;
    if (--counting_depth_ == 0) insert(json(counted_));
    return true;
  }

  bool open(json container) {
    if (stack_.size() >= limits_.max_depth) {
      return fail_here("JSON nesting deeper than " + std::to_string(limits_.max_depth) + " levels");
    }
    stack_.push_back(insert(std::move(container)));
    return true;
  }

  bool close() {
    if (stack_.back() == stream_array_) {
      *stream_array_ = json(streamed_);
      stream_array_ = nullptr;
    }
    stack_.pop_back();
    hand_on_element();
    return true;
  }

  std::string file_;
  Where where_;
  JsonLimits limits_;
  std::vector<std::string> count_only_;
  bool count_next_ = false;          // the key just read is one of count_only_
  std::size_t counting_depth_ = 0;   // > 0: inside a counted container
  std::uint64_t counted_ = 0;
  json root_;
  std::vector<json*> stack_;
  std::string key_;
  const JsonArrayStream* stream_ = nullptr;
  bool stream_next_ = false;        // the key just read names the streamed array
  json* stream_array_ = nullptr;    // that array, while it is read
  std::uint64_t streamed_ = 0;      // its elements handed on so far
};

// Line and column of byte `position` of the characters [it, end).
template <class It>
std::string line_and_column(It it, It end, std::size_t position) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < position && it != end; ++i, ++it) {
    if (*it == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(col);
}

std::string index_place(const std::string& base, std::size_t i) { return base + "[" + std::to_string(i) + "]"; }
std::string key_place(const std::string& base, const std::string& key) { return base.empty() ? key : base + "." + key; }

const json& require(const json& obj, const std::string& key, const std::string& file, const std::string& place) {
  auto it = obj.find(key);
  if (it == obj.end()) throw InputError(file, place.empty() ? "top level" : place, "missing \"" + key + "\"");
  return *it;
}

void require_object(const json& v, const std::string& file, const std::string& place) {
  if (!v.is_object()) throw InputError(file, place.empty() ? "top level" : place, "expected a JSON object");
}

void require_array(const json& v, const std::string& file, const std::string& place) {
  if (!v.is_array()) throw InputError(file, place, "expected a JSON array");
}

void reject_unknown_keys(const json& obj, std::initializer_list<const char*> allowed, const std::string& file,
                         const std::string& place) {
  std::set<std::string> ok(allowed.begin(), allowed.end());
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    if (!ok.count(it.key())) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      throw InputError(file, key_place(place, it.key()), "unknown key (expected one of: " + list + ")");
    }
  }
}

std::string optional_string(const json& obj, const std::string& key, const std::string& file,
                            const std::string& place) {
  auto it = obj.find(key);
  if (it == obj.end()) return {};
  if (!it->is_string()) throw InputError(file, key_place(place, key), "expected a string");
  return it->get<std::string>();
}

// Coordinates and lengths beyond this magnitude are rejected as absurd.
const Rational kMaxMagnitude(1000000000);
// What runs (docs/reliability.md, "Resource limits"): a polygon of 100 000
// vertices classifies in about 2 s in 50 MB, and the checker's time per
// certified piece grows linearly with the polygon (10 000 vertices: about
// 20 ms a piece). A chain of 30 links keeps every equation csgen writes
// within the checker's caps (64 terms a polynomial: a linear slice in all
// 2 (30 + 1) coordinates has 63; 64 slices: a state has at most 31 degrees
// of freedom), so every graph csgen generates can be verified.
constexpr std::size_t kMaxPolygonVertices = 100000;
constexpr std::size_t kMaxLinks = 30;

Rational bounded_number(const json& v, const std::string& file, const std::string& place) {
  NumberLimits limits;
  limits.max_chars = 200;
  limits.max_exponent = 100;
  Rational q = json_exact_number(v, file, place, limits);
  if (abs(q) > kMaxMagnitude) {
    throw InputError(file, place, "absurd magnitude " + to_decimal_string(q, 3) + " (|x| must be at most 1e9)");
  }
  return q;
}

ExactPoint read_point(const json& v, const std::string& file, const std::string& place) {
  if (!v.is_array() || v.size() != 2) throw InputError(file, place, "expected a point [x, y]");
  return {bounded_number(v[0], file, index_place(place, 0)), bounded_number(v[1], file, index_place(place, 1))};
}

Polygon read_polygon(const json& j, const std::string& file, const std::string& place) {
  require_object(j, file, place);
  reject_unknown_keys(j, {"vertices"}, file, place);
  const std::string vplace = key_place(place, "vertices");
  const json& vs = require(j, "vertices", file, place);
  require_array(vs, file, vplace);
  if (vs.size() > kMaxPolygonVertices) {
    throw InputError(file, vplace, std::to_string(vs.size()) + " vertices, more than the " + std::to_string(kMaxPolygonVertices) +
                                       " csgen accepts (beyond, generate and verify would take hours: docs/reliability.md)");
  }
  std::vector<ExactPoint> pts;
  for (std::size_t i = 0; i < vs.size(); ++i) pts.push_back(read_point(vs[i], file, index_place(vplace, i)));
  return Polygon(std::move(pts), file, place);
}

Chain read_chain(const json& j, const std::string& file, const std::string& place) {
  require_object(j, file, place);
  reject_unknown_keys(j, {"links", "joint_limits_deg"}, file, place);
  const std::string lplace = key_place(place, "links");
  const json& ls = require(j, "links", file, place);
  require_array(ls, file, lplace);
  if (ls.size() > kMaxLinks) {
    throw InputError(file, lplace, std::to_string(ls.size()) + " links, more than the " + std::to_string(kMaxLinks) +
                                       " csgen accepts (a longer chain's certificates exceed the checker's caps: docs/reliability.md)");
  }
  std::vector<Rational> lengths;
  for (std::size_t k = 0; k < ls.size(); ++k) lengths.push_back(bounded_number(ls[k], file, index_place(lplace, k)));
  std::vector<JointLimit> limits;
  if (auto it = j.find("joint_limits_deg"); it != j.end()) {
    const std::string jplace = key_place(place, "joint_limits_deg");
    require_array(*it, file, jplace);
    for (std::size_t i = 0; i < it->size(); ++i) {
      const json& pair = (*it)[i];
      std::string p = index_place(jplace, i);
      if (!pair.is_array() || pair.size() != 2) throw InputError(file, p, "expected [lo, hi] in degrees");
      limits.push_back({bounded_number(pair[0], file, index_place(p, 0)), bounded_number(pair[1], file, index_place(p, 1))});
    }
  }
  return Chain(std::move(lengths), std::move(limits), file, place);
}

std::vector<std::string> split_cf_text(const std::string& text) {
  // "{v0-e0, v1-e1}" or "v0-e0 v1-e1": split on commas and blanks, braces dropped.
  std::vector<std::string> out;
  std::string cur;
  for (char c : text) {
    if (c == '{' || c == '}' || c == ',' || c == ' ' || c == '\t') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

SeedSpec read_seed(const json& j, std::size_t chain_vertices, const std::string& file, const std::string& place) {
  require_object(j, file, place);
  reject_unknown_keys(j, {"cf", "guess", "name"}, file, place);
  SeedSpec seed;
  seed.place = place;
  const json& cf = require(j, "cf", file, place);
  const std::string cplace = key_place(place, "cf");
  if (cf.is_string()) {
    seed.pcs = split_cf_text(cf.get<std::string>());
  } else if (cf.is_array()) {
    for (std::size_t i = 0; i < cf.size(); ++i) {
      if (!cf[i].is_string()) throw InputError(file, index_place(cplace, i), "expected a PC string such as \"v0-e1\"");
      seed.pcs.push_back(cf[i].get<std::string>());
    }
  } else {
    throw InputError(file, cplace, "expected a list of PC strings");
  }
  if (seed.pcs.empty()) throw InputError(file, cplace, "a seed CF needs at least one PC");
  if (auto it = j.find("guess"); it != j.end()) {
    const std::string gplace = key_place(place, "guess");
    require_object(*it, file, gplace);
    reject_unknown_keys(*it, {"vertices"}, file, gplace);
    const std::string vplace = key_place(gplace, "vertices");
    const json& vs = require(*it, "vertices", file, gplace);
    require_array(vs, file, vplace);
    if (vs.size() != chain_vertices) {
      throw InputError(file, vplace,
                       "expected " + std::to_string(chain_vertices) + " chain vertices, got " + std::to_string(vs.size()));
    }
    std::vector<std::array<double, 2>> g;
    for (std::size_t i = 0; i < vs.size(); ++i) {
      ExactPoint p = read_point(vs[i], file, index_place(vplace, i));
      g.push_back({to_double(p.x), to_double(p.y)});
    }
    seed.guess = std::move(g);
  }
  return seed;
}

}  // namespace

json parse_json_exact(std::string_view text, const std::string& file, const JsonLimits& limits,
                      const std::vector<std::string>& count_only) {
  if (text.size() > limits.max_bytes) {
    throw InputError(file, "", "file is larger than " + std::to_string(limits.max_bytes >> 20) + " MiB");
  }
  ExactDomBuilder builder(file, [text](std::size_t p) { return line_and_column(text.begin(), text.end(), p); }, limits, count_only);
  json::sax_parse(text.begin(), text.end(), &builder, nlohmann::detail::input_format_t::json, true);
  return builder.take();
}

json read_json_file_exact_streaming(const std::string& path, const JsonArrayStream& stream, const JsonLimits& limits,
                                    std::size_t max_file_bytes) {
  // At most limits.max_bytes held at once: outside the streamed array, or in
  // one of its elements, or in all of them when the caller keeps them.
  TextIStream in(path, std::max(max_file_bytes, limits.max_bytes), limits.max_bytes);
  ExactDomBuilder builder(path, [&](std::size_t p) { return in.where(p); }, limits, {}, &stream);
  builder.on_release_ = [&] { in.release(); };
  json::sax_parse(in, &builder, nlohmann::detail::input_format_t::json, true);
  return builder.take();
}

json read_json_file_exact(const std::string& path, const JsonLimits& limits, const std::vector<std::string>& count_only) {
  const std::string text = read_file_text(path, limits.max_bytes);  // zstd-compressed or not
  return parse_json_exact(text, path, limits, count_only);
}

Rational json_exact_number(const json& v, const std::string& file, const std::string& place,
                           const NumberLimits& limits) {
  std::string dumped;
  std::string_view text;
  if (v.is_string()) {
    text = v.get_ref<const std::string&>();  // (no copy: certificates hold millions of numbers)
  } else if (v.is_number_integer() || v.is_number_unsigned()) {
    dumped = v.dump();
    text = dumped;
  } else {
    throw InputError(file, place, "expected a number");
  }
  ParsedNumber p = parse_exact_number(text, limits);
  if (!p.value) throw InputError(file, place, p.error + ": \"" + std::string(text.substr(0, 40)) + (text.size() > 40 ? "..." : "") + "\"");
  return *p.value;
}

Scene scene_from_json(const json& j, const std::string& file, const std::string& place) {
  require_object(j, file, place);
  reject_unknown_keys(j, {"name", "description", "units", "polygon", "chain", "seeds"}, file, place);
  Polygon polygon = read_polygon(require(j, "polygon", file, place), file, key_place(place, "polygon"));
  Chain chain = read_chain(require(j, "chain", file, place), file, key_place(place, "chain"));
  Scene scene{optional_string(j, "name", file, place),
              optional_string(j, "description", file, place),
              optional_string(j, "units", file, place),
              file,
              std::move(polygon),
              std::move(chain),
              {}};
  if (auto it = j.find("seeds"); it != j.end()) {
    const std::string splace = key_place(place, "seeds");
    require_array(*it, file, splace);
    for (std::size_t i = 0; i < it->size(); ++i) {
      scene.seeds.push_back(read_seed((*it)[i], scene.chain.vertex_count(), file, index_place(splace, i)));
    }
  }
  return scene;
}

Scene read_scene_file(const std::string& path) {
  JsonLimits limits;
  limits.max_bytes = std::size_t(16) << 20;
  return scene_from_json(read_json_file_exact(path, limits), path, "");
}

Scene parse_scene_text(std::string_view text, const std::string& source_name) {
  return scene_from_json(parse_json_exact(text, source_name), source_name, "");
}

json scene_to_json(const Scene& scene) {
  json j = json::object();
  if (!scene.name.empty()) j["name"] = scene.name;
  if (!scene.description.empty()) j["description"] = scene.description;
  if (!scene.units.empty()) j["units"] = scene.units;
  json vs = json::array();
  for (const auto& p : scene.polygon.vertices()) vs.push_back({to_exact_string(p.x), to_exact_string(p.y)});
  j["polygon"] = {{"vertices", vs}};
  json links = json::array();
  for (const auto& l : scene.chain.lengths()) links.push_back(to_exact_string(l));
  j["chain"] = {{"links", links}};
  if (scene.chain.has_joint_limits()) {
    json lim = json::array();
    for (const auto& l : scene.chain.joint_limits()) lim.push_back({to_exact_string(l.lo_deg), to_exact_string(l.hi_deg)});
    j["chain"]["joint_limits_deg"] = lim;
  }
  json seeds = json::array();
  for (const auto& s : scene.seeds) {
    json sj = {{"cf", s.pcs}};
    if (s.guess) {
      json g = json::array();
      for (const auto& v : *s.guess) g.push_back({v[0], v[1]});
      sj["guess"] = {{"vertices", g}};
    }
    seeds.push_back(sj);
  }
  if (!seeds.empty()) j["seeds"] = seeds;
  return j;
}

std::string_view builtin_paper_scene_text() {
  // Same content as scenes/tang_xiao_2007.json (a test checks they agree).
  static const char* text = R"({
  "name": "tang-xiao-2007-fig10",
  "description": "The example of Tang & Xiao (paper section VI, Fig. 10): triangle A with edges e0, e1, e2 of 3.6, 6.0 and 5.0 mm; chain B of three links of 4.8, 4.24 and 5.59 mm; a seed state of three PCs. The figure's exact placement is not printed: v0 of A is placed so that |e0| = 3.6 and |e2| = 5.0 to six digits. The paper reports an LN graph of 86 contact states in 23 s, and 26502 raw PC combinations reduced to 2098 hypotheses by the pruning rules.",
  "units": "mm",
  "polygon": {"vertices": [["1.996667", "2.99555"], ["0", "0"], ["6", "0"]]},
  "chain": {"links": ["4.8", "4.24", "5.59"]},
  "seeds": [
    {"cf": ["v0-e0", "v1-e1", "v2-e2"],
     "guess": {"vertices": [[3.359, 3.782], [-0.798, 1.382], [1.322, -2.290], [6.343, 0.168]]}}
  ]
})";
  return text;
}

const Scene& builtin_paper_scene() {
  static const Scene scene = parse_scene_text(builtin_paper_scene_text(), "<built-in paper example>");
  return scene;
}

}  // namespace csgen
