// vkvr info FILE: what a mesh holds (counts, bounds, fields and their ranges,
// boundary faces, degenerate / inverted / blanked cells), what a lattice
// holds (dimensions, spacing, origin, axes, stored type, fields and their
// ranges), or an EXR image's size and its vkvr.spec / vkvr.renderer header
// attributes.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cmd/commands.h"
#include "image/image.h"
#include "mesh/readers.h"
#include "util/error.h"

namespace vkvr::cmd {
namespace {

const std::string kFormatChoices = "vtk|vtu|vti|vtr|nrrd|nifti|slc|off|ucd|plot3d|exr";

struct InfoOptions {
  std::string file, format, solution;
  std::vector<std::string> options;
};

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The format from the extension, as documented in the command's help.
std::string guessFormat(const InfoOptions& o) {
  const std::filesystem::path path(o.file);
  std::string ext = lower(path.extension().string());
  if (ext == ".gz") ext = lower(path.stem().extension().string()) + ext;
  if (ext == ".vtk") return "vtk";
  if (ext == ".vtu") return "vtu";
  if (ext == ".vti") return "vti";
  if (ext == ".vtr") return "vtr";
  if (ext == ".nrrd" || ext == ".nhdr") return "nrrd";
  if (ext == ".nii" || ext == ".nii.gz") return "nifti";
  if (ext == ".slc") return "slc";
  if (ext == ".off") return "off";
  if (ext == ".inp") return "ucd";
  if (ext == ".exr") return "exr";
  if (ext == ".xyz" || ext == ".x" || ext == ".g" || (ext == ".bin" && !o.solution.empty())) return "plot3d";
  throw InputError(o.file, "", "cannot tell the format from the extension '" + ext +
                                   "'; give --format " + kFormatChoices);
}

void printExr(const std::string& file) {
  const ImageFile img = readExr(file);
  std::cout << "file: " << file << "\nformat: exr\nsize: " << img.image.width << " x " << img.image.height
            << "\nchannels: R G B A, float32 (a missing A reads as 1)\n";
  for (const char* key : {kSpecAttribute, kRendererAttribute}) {
    const auto it = img.attributes.find(key);
    std::cout << key << ": " << (it == img.attributes.end() ? "(absent)" : it->second) << "\n";
  }
  for (const auto& [key, value] : img.attributes)
    if (key != kSpecAttribute && key != kRendererAttribute) std::cout << "attribute " << key << ": " << value << "\n";
}

// Each field's name, location, components (and stored type, where given)
// and its range per component, NaN/Inf counted apart.
void printFields(const std::vector<MeshField>& fields, bool withType) {
  std::cout << "fields:" << (fields.empty() ? " none" : "") << "\n";
  for (const MeshField& f : fields) {
    std::cout << "  " << f.name << " (" << (f.location == FieldLocation::Vertex ? "vertex" : "cell") << ", "
              << f.components << (f.components == 1 ? " component" : " components")
              << (withType && !f.sampleType.empty() ? ", " + f.sampleType : "") << ")";
    const size_t k = size_t(f.components);
    int64_t nonfinite = 0;
    for (size_t c = 0; c < k; ++c) {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (size_t i = c; i < f.values.size(); i += k) {
        if (!std::isfinite(f.values[i])) {
          ++nonfinite;
          continue;
        }
        lo = std::min(lo, f.values[i]);
        hi = std::max(hi, f.values[i]);
      }
      std::cout << " [" << lo << ", " << hi << "]";
    }
    if (nonfinite) std::cout << " (" << nonfinite << " NaN/Inf)";
    std::cout << "\n";
  }
}

void printBounds(glm::dvec3 lo, glm::dvec3 hi) {
  std::cout << "bounds: x [" << lo.x << ", " << hi.x << "] y [" << lo.y << ", " << hi.y << "] z [" << lo.z << ", "
            << hi.z << "]\n";
}

void printMesh(const TetMesh& mesh) {
  const TetTopology topo = buildTopology(mesh);
  const MeshDiagnostics& d = mesh.diagnostics;
  std::cout << "points: " << mesh.points.size() << "\ntets: " << mesh.tets.size() << "\nsource cells:";
  for (const auto& [type, count] : d.source_cells) std::cout << " " << type << " " << count;
  std::cout << "\n";
  if (!mesh.points.empty()) {
    glm::dvec3 lo = mesh.points[0], hi = lo;
    for (const glm::dvec3& p : mesh.points) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
    printBounds(lo, hi);
  }
  double volume = 0, smallest = std::numeric_limits<double>::infinity();
  for (const auto& t : mesh.tets) {
    const double v = signedVolume(mesh.points[size_t(t[0])], mesh.points[size_t(t[1])], mesh.points[size_t(t[2])],
                                  mesh.points[size_t(t[3])]);
    volume += v;
    smallest = std::min(smallest, v);
  }
  std::cout << "volume: " << volume << "\nsmallest tet volume: " << smallest << "\n";
  printFields(mesh.fields, false);
  std::cout << "boundary faces: " << topo.boundary.size() << "\nnon-manifold faces: " << topo.nonmanifold_faces
            << "\ndegenerate cells: " << d.degenerate_cells << " (" << d.degenerate_tets
            << " zero-volume tets dropped)\ninverted cells: " << d.inverted_cells
            << " (reoriented)\nblanked points: " << d.blanked_points << "\ndropped cells: " << d.dropped_cells
            << "\nskipped non-volume cells: " << d.skipped_cells << "\n";
  for (const std::string& n : d.notes) std::cout << "note: " << n << "\n";
}

// A lattice as read: its shape and placement in the file's coordinates
// (sample (i, j, k) at origin + axes * (x_i, y_j, z_k)), then its fields.
void printLattice(const RegularGrid& g) {
  const auto& c = g.coords;
  std::cout << "lattice: " << (g.rectilinear ? "rectilinear" : "regular") << "\ndimensions: " << g.dims[0] << " x "
            << g.dims[1] << " x " << g.dims[2] << "\nsamples: " << g.pointCount() << "\ncells: " << g.cellCount()
            << "\nspacing:";
  if (g.rectilinear)
    std::cout << " rectilinear (x [" << c[0].front() << ", " << c[0].back() << "] y [" << c[1].front() << ", "
              << c[1].back() << "] z [" << c[2].front() << ", " << c[2].back() << "] along the axes)";
  else
    for (const auto& axis : c) std::cout << " " << axis[1] - axis[0];
  // + 0.0: a reversed axis's zero components print as 0, not -0.
  std::cout << "\norigin: " << g.origin.x + 0.0 << " " << g.origin.y + 0.0 << " " << g.origin.z + 0.0 << "\naxes:";
  for (int a = 0; a < 3; ++a)
    std::cout << " " << char('i' + a) << " (" << g.axes[a].x + 0.0 << ", " << g.axes[a].y + 0.0 << ", "
              << g.axes[a].z + 0.0 << ")";
  std::cout << "\n";
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
  for (int corner = 0; corner < 8; ++corner) {
    const glm::dvec3 p = g.point(corner & 1 ? g.dims[0] - 1 : 0, corner & 2 ? g.dims[1] - 1 : 0,
                                 corner & 4 ? g.dims[2] - 1 : 0);
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  printBounds(lo, hi);
  std::cout << "sample type: " << (g.sampleType.empty() ? "(no fields)" : g.sampleType) << "\n";
  printFields(g.fields, true);
  for (const std::string& n : g.diagnostics.notes) std::cout << "note: " << n << "\n";
}

void printGrid(const InfoOptions& o, const std::string& format) {
  GridSpec grid;
  grid.path = o.file;
  grid.format = format;
  grid.solution_path = o.solution;
  for (const std::string& kv : o.options) {
    const size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError("", "--option " + kv, "expected KEY=VALUE");
    grid.reader_options[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  const GridData data = readGrid(grid);
  std::cout << "file: " << o.file << "\n";
  if (!o.solution.empty()) std::cout << "solution: " << o.solution << "\n";
  std::cout << "format: " << format << "\n";
  if (const RegularGrid* lattice = std::get_if<RegularGrid>(&data))
    printLattice(*lattice);
  else
    printMesh(std::get<TetMesh>(data));
}

}  // namespace

void registerInfoCommand(CLI::App& app) {
  auto o = std::make_shared<InfoOptions>();
  auto* info = app.add_subcommand("info", "Describe a mesh (counts, bounds, fields, boundary, bad cells), a lattice "
                                          "(dimensions, spacing, origin, axes, type, fields) or an EXR");
  info->add_option("FILE", o->file,
                   "mesh (.vtk .vtu .off .inp, PLOT3D .xyz/.bin), lattice (.vtk .vti .vtr .nrrd .nhdr .nii "
                   ".nii.gz .slc) or image (.exr)")
      ->required();
  info->add_option("--format", o->format, kFormatChoices + " (default: from the extension)")
      ->check(CLI::IsMember({"vtk", "vtu", "vti", "vtr", "nrrd", "nifti", "slc", "off", "ucd", "plot3d", "exr"}));
  info->add_option("--solution", o->solution, "PLOT3D solution (q) file");
  info->add_option("--option", o->options, "reader option KEY=VALUE (PLOT3D: iblank, multigrid, gamma)");
  info->callback([o] {
    const std::string format = o->format.empty() ? guessFormat(*o) : o->format;
    // Only the PLOT3D reader reads a solution file and options; others would ignore them.
    for (const auto& [option, given] : {std::pair{"--solution", !o->solution.empty()}, {"--option", !o->options.empty()}})
      if (given && format != "plot3d")
        throw InputError("", option, "applies to PLOT3D grids only, and " + o->file + " is read as " + format +
                                         "; drop " + option + (o->format.empty() ? ", or give --format plot3d" : ""));
    if (format == "exr")
      printExr(o->file);
    else
      printGrid(*o, format);
  });
}

}  // namespace vkvr::cmd
