// CSV of a vertex or patch bake, for analysis in a spreadsheet or numpy.
#include <cstdio>

#include "bake/bake_export.h"
#include "core/atomic_file.h"
#include "core/error.h"

namespace obscura {

void write_bake_csv(const std::string& path, const BakeElements& elements, const BakeValues& values) {
  if (elements.target == BakeTarget::Atlas)
    throw InputError(path, "", "CSV holds vertex and patch bakes; write an atlas to .exr, .png or .glb");
  // The ao column only when it was baked: an empty field would read as NaN in numpy and pandas.
  const bool ao = !values.ao.empty(), ambient = !values.ambient.empty();
  // The local IA (--ambient local) beside W: the element's indirect light is R x IA x W.
  std::string out = std::string("x,y,z,nx,ny,nz,r,g,b") + (ao ? ",ao" : "") + (ambient ? ",ia_r,ia_g,ia_b" : "") + "\n";
  out.reserve(out.size() + elements.elements.size() * 120);
  char line[320];
  for (size_t i = 0; i < elements.elements.size(); ++i) {
    const BakeElement& e = elements.elements[i];
    const Rgb w = values.obscurance[i];
    // %.9g: every float survives the round trip through text exactly.
    int len = std::snprintf(line, sizeof line, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", e.position.x,
                            e.position.y, e.position.z, e.normal.x, e.normal.y, e.normal.z, w.r, w.g, w.b);
    if (ao) len += std::snprintf(line + len, sizeof line - size_t(len), ",%.9g", values.ao[i]);
    if (ambient) {
      const Rgb ia = values.ambient[i];
      len += std::snprintf(line + len, sizeof line - size_t(len), ",%.9g,%.9g,%.9g", ia.r, ia.g, ia.b);
    }
    out.append(line, size_t(len));
    out += '\n';
  }
  write_file_atomically(path, out);
}

}  // namespace obscura
