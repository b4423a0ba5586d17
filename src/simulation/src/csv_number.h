#pragma once
// The history CSV's numbers: the text of printf("%.9g") (and of fmt's "{:.9g}"), written
// faster. Formatting a double to nine significant digits exactly needs either big-number
// arithmetic or a correctly rounded shortest form to start from; fmt's fixed-precision path
// costs about 60 ns a value here, a third of the small case's output phase (issue 11).
namespace vbi::simulation::csv {

/// Characters write_g9 may write (sign, nine digits, point, exponent), with room to spare.
constexpr int kG9MaxChars = 32;

/// Writes x as printf("%.9g", x) would, from `out` on (no terminator); returns the end.
char* write_g9(double x, char* out);

}  // namespace vbi::simulation::csv
