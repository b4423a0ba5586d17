#pragma once
// The CSVs' numbers: the text of printf("%.9g") and printf("%.6e") (and of fmt's "{:.9g}",
// "{:.6e}"), written faster. Formatting a double to nine significant digits exactly needs either
// big-number arithmetic or a correctly rounded shortest form to start from; fmt's fixed-precision
// path costs about 60 ns a value here, a third of the small case's output phase (issue 11).
namespace vbi::simulation::csv {

/// Characters write_g9 may write (sign, nine digits, point, exponent), with room to spare.
constexpr int kG9MaxChars = 32;

/// Writes x as printf("%.9g", x) would, from `out` on (no terminator); returns the end.
char* write_g9(double x, char* out);

/// Writes x as printf("%.6e", x) would (the deck-modes and envelope CSVs); returns the end.
char* write_e6(double x, char* out);

}  // namespace vbi::simulation::csv
