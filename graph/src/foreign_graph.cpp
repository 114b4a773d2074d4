#include "csgen/graph/foreign_graph.h"

#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>
#include <nlohmann/json.hpp>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "csgen/kernel/file_text.h"
#include "csgen/kernel/input_error.h"
#include "csgen/kernel/scene_io.h"

namespace csgen {
namespace {

using json = nlohmann::json;

constexpr std::size_t kMaxBytes = std::size_t(512) << 20;

// A coordinate: the double a number's text denotes, taken exactly; "p/q"
// (or any string with a '/') exactly as the fraction.
Rational coordinate(std::string_view text, const std::string& file, const std::string& place, double* as_double) {
  ParsedNumber p = parse_exact_number(text);
  if (!p.value) throw InputError(file, place, p.error + ": \"" + std::string(text.substr(0, 40)) + "\"");
  if (text.find('/') != std::string_view::npos) {
    *as_double = to_double(*p.value);
    return *p.value;
  }
  const std::string s(text);
  errno = 0;
  const double d = std::strtod(s.c_str(), nullptr);
  if (!std::isfinite(d)) throw InputError(file, place, "\"" + s.substr(0, 40) + "\" is not a finite binary64 number");
  *as_double = d;
  return rational_from_double(d);
}

// The chain's vertices from a list of n + 1 [x, y] pairs (JSON form).
void read_json_vertices(const json& v, const Scene& scene, const std::string& file, const std::string& place,
                        ForeignState& out) {
  const std::size_t count = scene.chain.vertex_count();
  if (!v.is_array()) throw InputError(file, place, "expected a list of [x, y] chain vertices");
  if (v.size() != count) {
    throw InputError(file, place, "expected " + std::to_string(count) + " chain vertices, got " + std::to_string(v.size()));
  }
  for (std::size_t k = 0; k < count; ++k) {
    const std::string pp = place + "[" + std::to_string(k) + "]";
    if (!v[k].is_array() || v[k].size() != 2) throw InputError(file, pp, "expected [x, y]");
    std::array<double, 2> f{};
    Rational xy[2];
    for (int c = 0; c < 2; ++c) {
      const json& n = v[k][std::size_t(c)];
      const std::string cp = pp + "[" + std::to_string(c) + "]";
      std::string text;
      if (n.is_string()) {
        text = n.get<std::string>();
      } else if (n.is_number_integer() || n.is_number_unsigned()) {
        text = n.dump();
      } else {
        throw InputError(file, cp, "expected a number");
      }
      xy[c] = coordinate(text, file, cp, &f[std::size_t(c)]);
    }
    out.vertices.push_back({xy[0], xy[1]});
    out.float_vertices.push_back(f);
  }
}

// "x0,y0 x1,y1 ..." (GraphML data) or a JSON list.
void read_text_vertices(const std::string& text, const Scene& scene, const std::string& file, const std::string& place,
                        ForeignState& out) {
  std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && text[first] == '[') {
    json v;
    try {
      v = parse_json_exact(text, file);
    } catch (const InputError& e) {
      throw InputError(file, place, "vertices: " + e.problem());
    }
    read_json_vertices(v, scene, file, place, out);
    return;
  }
  std::istringstream in(text);
  std::string item;
  std::vector<std::string> items;
  while (in >> item) items.push_back(item);
  const std::size_t count = scene.chain.vertex_count();
  if (items.size() != count) {
    throw InputError(file, place, "expected " + std::to_string(count) + " chain vertices \"x,y\", got " + std::to_string(items.size()));
  }
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t comma = items[k].find(',');
    const std::string pp = place + " vertex " + std::to_string(k);
    if (comma == std::string::npos) throw InputError(file, pp, "expected \"x,y\", got \"" + items[k].substr(0, 40) + "\"");
    std::array<double, 2> f{};
    Rational x = coordinate(std::string_view(items[k]).substr(0, comma), file, pp, &f[0]);
    Rational y = coordinate(std::string_view(items[k]).substr(comma + 1), file, pp, &f[1]);
    out.vertices.push_back({x, y});
    out.float_vertices.push_back(f);
  }
}

ContactFormation read_cf(const json& cf, const Scene& scene, const std::string& file, const std::string& place) {
  if (cf.is_string()) return parse_contact_formation(cf.get<std::string>(), scene, file, place);
  if (!cf.is_array()) throw InputError(file, place, "expected a list of PCs such as [\"v0-e0\", \"v1-e1\"]");
  std::vector<std::string> pcs;
  for (std::size_t k = 0; k < cf.size(); ++k) {
    if (!cf[k].is_string()) throw InputError(file, place + "[" + std::to_string(k) + "]", "expected a PC such as \"v0-e0\"");
    pcs.push_back(cf[k].get<std::string>());
  }
  return parse_contact_formation(pcs, scene, file, place);
}

const json& member(const json& j, const char* key, const std::string& file, const std::string& place) {
  auto it = j.find(key);
  if (it == j.end()) throw InputError(file, place, std::string("missing \"") + key + "\"");
  return *it;
}

int state_index(const json& v, std::size_t states, const std::string& file, const std::string& place) {
  if (!v.is_number_integer() && !v.is_number_unsigned()) throw InputError(file, place, "expected a state index");
  const long long i = v.get<long long>();
  if (i < 0 || std::size_t(i) >= states) {
    throw InputError(file, place, "state index " + std::to_string(i) + " is out of range (" + std::to_string(states) + " states)");
  }
  return int(i);
}

ForeignGraph from_json(const json& root, const std::string& file, const Scene& scene, const ForeignLimits& limits) {
  ForeignGraph g;
  g.source = file;
  if (!root.is_object()) throw InputError(file, "", "expected a JSON object with \"states\" and \"edges\"");
  const bool own = root.contains("format");
  if (own) {
    const json& f = root["format"];
    if (!f.is_string() || f.get<std::string>() != "csgen-graph/1") {
      throw InputError(file, "format", "not a foreign graph ({\"states\", \"edges\"}) nor a csgen-graph/1 file");
    }
  }
  g.format = own ? "csgen-graph/1" : "foreign";
  const json& states = member(root, "states", file, "");
  if (!states.is_array()) throw InputError(file, "states", "expected a list");
  if (states.size() > limits.max_states) {
    throw InputError(file, "states", "more than " + std::to_string(limits.max_states) + " states");
  }
  for (std::size_t i = 0; i < states.size(); ++i) {
    const std::string place = "states[" + std::to_string(i) + "]";
    if (!states[i].is_object()) throw InputError(file, place, "expected an object with \"cf\" and \"vertices\"");
    ForeignState s;
    s.place = place;
    s.cf = read_cf(member(states[i], "cf", file, place), scene, file, place + ".cf");
    read_json_vertices(member(states[i], "vertices", file, place), scene, file, place + ".vertices", s);
    if (own && states[i].contains("representatives") && states[i]["representatives"].is_array()) {
      const json& reps = states[i]["representatives"];
      for (std::size_t k = 0; k < reps.size() && k < 64; ++k) {
        const std::string rp = place + ".representatives[" + std::to_string(k) + "]";
        if (!reps[k].is_object()) throw InputError(file, rp, "expected an object");
        ForeignState rep;
        read_json_vertices(member(reps[k], "vertices", file, rp), scene, file, rp + ".vertices", rep);
        s.more_vertices.push_back(std::move(rep.float_vertices));
      }
    }
    g.states.push_back(std::move(s));
  }
  const char* edges_key = own ? "transitions" : "edges";
  const json& edges = member(root, edges_key, file, "");
  if (!edges.is_array()) throw InputError(file, edges_key, "expected a list");
  if (edges.size() > limits.max_edges) {
    throw InputError(file, edges_key, "more than " + std::to_string(limits.max_edges) + " edges");
  }
  std::set<std::pair<int, int>> seen;  // csgen's directed transitions: each undirected pair once
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const std::string place = std::string(edges_key) + "[" + std::to_string(k) + "]";
    const json& e = edges[k];
    ForeignEdge fe;
    fe.place = place;
    if (e.is_array()) {
      if (e.size() != 2) throw InputError(file, place, "expected [i, j]");
      fe.from = state_index(e[0], g.states.size(), file, place + "[0]");
      fe.to = state_index(e[1], g.states.size(), file, place + "[1]");
    } else if (e.is_object()) {
      fe.from = state_index(member(e, "from", file, place), g.states.size(), file, place + ".from");
      fe.to = state_index(member(e, "to", file, place), g.states.size(), file, place + ".to");
    } else {
      throw InputError(file, place, "expected [i, j]");
    }
    if (own && !seen.insert(std::minmax(fe.from, fe.to)).second) continue;
    g.edges.push_back(std::move(fe));
  }
  return g;
}

// Rejects XML nested deeper than the JSON reader allows (the XML parser
// recurses), before parsing.
void check_xml_depth(std::string_view text, const std::string& file) {
  int depth = 0;
  for (std::size_t p = 0; (p = text.find('<', p)) != std::string_view::npos; ++p) {
    if (p + 1 >= text.size()) break;
    const char c = text[p + 1];
    if (c == '?' || c == '!') continue;
    const std::size_t close = text.find('>', p);
    if (close == std::string_view::npos) break;
    if (c == '/') {
      --depth;
    } else if (text[close - 1] != '/') {
      if (++depth > 64) throw InputError(file, "", "XML nested deeper than 64 elements");
    }
  }
}

// An XML attribute (GraphML's names hold dots, the ptree path separator).
std::string attribute(const boost::property_tree::ptree& node, const std::string& name, const std::string& otherwise = "") {
  const auto attrs = node.get_child_optional("<xmlattr>");
  if (!attrs) return otherwise;
  const auto it = attrs->find(name);
  return it == attrs->not_found() ? otherwise : it->second.data();
}

ForeignGraph from_graphml(std::string_view text, const std::string& file, const Scene& scene, const ForeignLimits& limits) {
  namespace pt = boost::property_tree;
  check_xml_depth(text, file);
  pt::ptree tree;
  try {
    std::istringstream in{std::string(text)};
    pt::read_xml(in, tree);
  } catch (const pt::xml_parser_error& e) {
    throw InputError(file, "line " + std::to_string(e.line()), "not well-formed XML: " + e.message());
  }
  const auto root = tree.get_child_optional("graphml");
  if (!root) throw InputError(file, "", "no <graphml> element");
  // <key id=".." for="node" attr.name="cf"/>: which data keys hold the CF and the vertices.
  std::string cf_key, vertices_key;
  for (const auto& [name, node] : *root) {
    if (name != "key") continue;
    const std::string attr = attribute(node, "attr.name", ""), id = attribute(node, "id", "");
    const std::string for_what = attribute(node, "for", "node");
    if (for_what != "node" && for_what != "all") continue;
    if (attr == "cf") cf_key = id;
    if (attr == "vertices") vertices_key = id;
  }
  if (cf_key.empty()) throw InputError(file, "graphml", "no node key with attr.name=\"cf\"");
  if (vertices_key.empty()) throw InputError(file, "graphml", "no node key with attr.name=\"vertices\" (chain vertices \"x0,y0 x1,y1 ...\")");
  const auto graph = root->get_child_optional("graph");
  if (!graph) throw InputError(file, "graphml", "no <graph> element");
  ForeignGraph g;
  g.source = file;
  g.format = "graphml";
  // A directed graph (csgen's own export: transitions are directed
  // motions, both directions often present) gives each pair once.
  const bool directed = attribute(*graph, "edgedefault", "undirected") == "directed";
  std::set<std::pair<int, int>> seen;
  std::map<std::string, int> index;
  for (const auto& [name, node] : *graph) {
    if (name != "node") continue;
    const std::string id = attribute(node, "id", "");
    const std::string place = "node " + (id.empty() ? "#" + std::to_string(g.states.size()) : id);
    if (id.empty()) throw InputError(file, place, "a node without an id");
    if (g.states.size() >= limits.max_states) throw InputError(file, place, "more than " + std::to_string(limits.max_states) + " nodes");
    if (!index.emplace(id, int(g.states.size())).second) throw InputError(file, place, "node id given twice");
    ForeignState s;
    s.place = place;
    std::string cf, vertices;
    bool has_cf = false, has_vertices = false;
    for (const auto& [dn, data] : node) {
      if (dn != "data") continue;
      const std::string key = attribute(data, "key", "");
      if (key == cf_key) cf = data.data(), has_cf = true;
      if (key == vertices_key) vertices = data.data(), has_vertices = true;
    }
    if (!has_cf) throw InputError(file, place, "no cf data");
    if (!has_vertices) throw InputError(file, place, "no vertices data");
    s.cf = parse_contact_formation(cf, scene, file, place + " cf");
    read_text_vertices(vertices, scene, file, place + " vertices", s);
    g.states.push_back(std::move(s));
  }
  for (const auto& [name, edge] : *graph) {
    if (name != "edge") continue;
    const std::string place = "edge " + attribute(edge, "id", "#" + std::to_string(g.edges.size()));
    if (g.edges.size() >= limits.max_edges) throw InputError(file, place, "more than " + std::to_string(limits.max_edges) + " edges");
    ForeignEdge fe;
    fe.place = place;
    auto end = [&](const char* attr) {
      const std::string id = attribute(edge, attr);
      auto it = index.find(id);
      if (it == index.end()) throw InputError(file, place, std::string(attr) + " \"" + id.substr(0, 40) + "\" is no node");
      return it->second;
    };
    fe.from = end("source");
    fe.to = end("target");
    if (directed && !seen.insert(std::minmax(fe.from, fe.to)).second) continue;
    g.edges.push_back(std::move(fe));
  }
  return g;
}

}  // namespace

ForeignGraph parse_foreign_graph(std::string_view text, const std::string& name, const Scene& scene,
                                 const ForeignLimits& limits) {
  const std::size_t first = text.find_first_not_of(" \t\r\n\xef\xbb\xbf");
  if (first != std::string_view::npos && text[first] == '<') return from_graphml(text, name, scene, limits);
  JsonLimits jl;
  jl.max_bytes = kMaxBytes;
  // A csgen graph file's certificates are not needed here: skimmed.
  const json root = parse_json_exact(text, name, jl, {"certificate", "samples", "joins"});
  return from_json(root, name, scene, limits);
}

ForeignGraph read_foreign_graph(const std::string& path, const Scene& scene, const ForeignLimits& limits) {
  return parse_foreign_graph(read_file_text(path, kMaxBytes), path, scene, limits);  // zstd-compressed or not
}

std::string foreign_graph_text(const std::vector<ForeignState>& states, const std::vector<ForeignEdge>& edges) {
  json j;
  j["states"] = json::array();
  for (const auto& s : states) {
    json cf = json::array();
    for (const auto& pc : s.cf.pcs()) cf.push_back(to_string(pc));
    j["states"].push_back({{"cf", cf}, {"vertices", s.float_vertices}});
  }
  j["edges"] = json::array();
  for (const auto& e : edges) j["edges"].push_back({e.from, e.to});
  return j.dump(1);
}

}  // namespace csgen
