// The names a scene's parameters may have: declared, or free in its formulas (core/scene.h).
#include "core/scene.h"

#include "core/expr/parser.h"

#include <algorithm>

namespace sc {

namespace {

void sortedOnce(std::vector<std::string>& names) {
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
}

} // namespace

std::vector<ParameterRange> formulaParameters(const std::string& formula, const std::vector<ParameterRange>& known) {
  std::vector<ParameterRange> out;
  for (const std::string& name : expr::parameterNames(expr::parse(formula))) {
    ParameterRange range{name, 1.0, 0.0, 2.0};
    for (const ParameterRange& k : known)
      if (k.name == name) range = k;
    out.push_back(range);
  }
  return out;
}

void rememberParameter(std::vector<ParameterRange>& known, const ParameterRange& p) {
  for (ParameterRange& k : known)
    if (k.name == p.name) {
      k = p;
      return;
    }
  known.push_back(p);
}

std::vector<std::string> Scene::formulaParameterNames() const {
  std::vector<std::string> names;
  for (int i = 0; i < surfaceCount(); ++i) {
    try {
      const std::vector<std::string> free = expr::parameterNames(expr::parse(surface(i).formula));
      names.insert(names.end(), free.begin(), free.end());
    } catch (const expr::FormulaError&) {
    }
  }
  sortedOnce(names);
  return names;
}

std::vector<std::string> Scene::parameterNames() const {
  std::vector<std::string> names = formulaParameterNames();
  for (int i = 0; i < surfaceCount(); ++i)
    for (const ParameterRange& p : parametersOf(i)) names.push_back(p.name);
  sortedOnce(names);
  return names;
}

void checkDeclaredParameters(const Scene& scene, const std::string& file,
                             const std::function<int(const std::string&)>& line) {
  const std::vector<std::string> used = scene.formulaParameterNames();
  std::string list;
  for (const std::string& n : used) list += (list.empty() ? "" : ", ") + n;
  for (int i = 0; i < scene.surfaceCount(); ++i)
    for (const ParameterRange& p : scene.parametersOf(i))
      if (!std::binary_search(used.begin(), used.end(), p.name))
        throw SceneError(file, line(p.name),
                         "parameter " + p.name + " is not in the formula" +
                             (list.empty() ? std::string(" (it has none)") : " (its parameters: " + list + ")") +
                             ": remove it, or fix its name");
}

} // namespace sc
