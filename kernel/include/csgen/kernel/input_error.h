#pragma once
// The one error type for bad input: it names the file, the place in it and the
// problem, and the command line prints it as one line and exits with code 2.

#include <stdexcept>
#include <string>

namespace csgen {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string place, std::string problem)
      : std::runtime_error(compose(file, place, problem)),
        file_(std::move(file)),
        place_(std::move(place)),
        problem_(std::move(problem)) {}

  const std::string& file() const { return file_; }
  const std::string& place() const { return place_; }
  const std::string& problem() const { return problem_; }

 private:
  static std::string compose(const std::string& file, const std::string& place, const std::string& problem) {
    std::string s = file;
    if (!place.empty()) s += (s.empty() ? "" : ": ") + place;
    return s + (s.empty() ? "" : ": ") + problem;
  }
  std::string file_, place_, problem_;
};

}  // namespace csgen
