# Writes OUTPUT, a C++ source defining robotune::detail::seed_problem_text(), from INPUT.
file(READ ${INPUT} content)
set(delim "SEED_YAML")
file(WRITE ${OUTPUT}.tmp
"// Generated from problems/scara_seed.yaml by cmake/embed_text.cmake. Do not edit.
#include <string_view>
namespace robotune::detail {
std::string_view seed_problem_text() {
  static constexpr const char text[] = R\"${delim}(${content})${delim}\";
  return std::string_view(text, sizeof(text) - 1);
}
}  // namespace robotune::detail
")
file(RENAME ${OUTPUT}.tmp ${OUTPUT})
