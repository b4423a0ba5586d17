#pragma once
// A Model as a CalculiX (Abaqus-syntax) input deck with a *FREQUENCY step, so a second
// FE program can check vbi's bridge and users can take the model into their own tools.
// The element and section mapping, and what it cannot represent, are documented in
// docs/calculix-export.md.
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "vbi/fem/model.h"

namespace vbi::fem {

struct CalculixOptions {
  int modes = 10;       ///< eigenpairs the *FREQUENCY step asks for, >= 1
  std::string heading;  ///< one line for *HEADING (free text)
};

/// What the writer produced, and every place where the deck differs from vbi's model.
struct CalculixDeck {
  int nodes = 0;     ///< CalculiX nodes written (vbi nodes, mid-side nodes, inertia nodes)
  int elements = 0;  ///< CalculiX elements written
  std::vector<std::string> notes;  ///< approximations made for this model, one sentence each
};

/// Writes `model` as a CalculiX 2.x input deck. vbi node n becomes CalculiX node n + 1.
/// Throws vbi::InputError for a model that fails validate().
CalculixDeck write_calculix_deck(std::ostream& out, const Model& model,
                                 const CalculixOptions& options);

/// Natural frequencies (Hz, ascending) from the eigenvalue table of a CalculiX .dat file.
/// Throws vbi::Error if the file cannot be read or holds no eigenvalue table.
std::vector<double> read_calculix_frequencies(const std::filesystem::path& dat_file);

}  // namespace vbi::fem
