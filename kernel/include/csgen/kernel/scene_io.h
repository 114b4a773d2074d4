#pragma once
// Reading and writing scene files (DESIGN.md §6) exactly.
//
// JSON is read through nlohmann's SAX interface so that every number keeps its
// decimal text: floats become their text, which parse_exact_number reads
// exactly. Numbers may also be given as strings ("4.24", "106/25").

#include <nlohmann/json_fwd.hpp>

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "csgen/kernel/rational.h"
#include "csgen/kernel/scene.h"

namespace csgen {

struct JsonLimits {
  std::size_t max_bytes = std::size_t(512) << 20;  // whole file
  std::size_t max_depth = 64;                      // nesting of arrays/objects
  NumberLimits number;
};

// Parses JSON text; float literals are stored as JSON strings holding their
// exact text. Errors (InputError) name `file` and the line and column.
//
// `count_only`: an array or object under one of these keys is parsed (and
// must be valid JSON) but stored as the number of its elements, which lets a
// reader that only draws skim a graph file's witness paths.
nlohmann::json parse_json_exact(std::string_view text, const std::string& file, const JsonLimits& limits = {},
                                const std::vector<std::string>& count_only = {});
nlohmann::json read_json_file_exact(const std::string& path, const JsonLimits& limits = {},
                                    const std::vector<std::string>& count_only = {});

// Reading a document whose bulk is one top-level array (a graph file's
// transitions) without holding that array: its elements are handed to
// `element` one at a time as they are parsed (each a DOM of its own, freed
// when the call returns), and `opened` is called when the array starts,
// with the members read before it (a reader can prepare what the elements
// need when the file writes them first, and release the members it has
// taken in, e.g. by setting them to null). The returned DOM holds the rest of
// the document, and under `key` the number of elements handed on. Errors
// thrown by the callbacks pass through.
struct JsonArrayStream {
  std::string key;
  std::function<void(nlohmann::json& before)> opened;
  // Returns true when it has dropped the element (kept nothing of it): the
  // text read so far then no longer counts against limits.max_bytes.
  std::function<bool(nlohmann::json&& element, std::size_t index)> element;
};
// The file is read as a stream (TextIStream: decompressed as it is read),
// so neither its text nor that array is ever held whole. The file may be up
// to max_file_bytes long; at most limits.max_bytes of it is held at once
// (what is not streamed, one element, and the elements not dropped), so a
// hostile file cannot make the reader hold more. A syntax error is placed
// by line and column in the chunk being read, else by byte.
nlohmann::json read_json_file_exact_streaming(const std::string& path, const JsonArrayStream& stream,
                                              const JsonLimits& limits = {}, std::size_t max_file_bytes = 0);

// An exact number from a JSON value (number or numeric string).
Rational json_exact_number(const nlohmann::json& v, const std::string& file, const std::string& place,
                           const NumberLimits& limits = {});

// Builds and validates a scene from its JSON form; `place` prefixes error
// places (e.g. "scene" inside a graph file, "" for a scene file).
Scene scene_from_json(const nlohmann::json& j, const std::string& file, const std::string& place = "");

Scene read_scene_file(const std::string& path);
Scene parse_scene_text(std::string_view text, const std::string& source_name);

// The scene in scene-file form, exact numbers as strings (reads back equal).
nlohmann::json scene_to_json(const Scene& scene);

// The paper's example (Tang & Xiao 2007, Fig. 10), built in.
const Scene& builtin_paper_scene();
std::string_view builtin_paper_scene_text();

}  // namespace csgen
