#pragma once
// Hot loops of the modal coupled step over the ~1,400 modes, compiled three times: for
// AVX-512F, for AVX2+FMA and for baseline x86-64 (SSE2), chosen once at run time by the
// CPU's features (__builtin_cpu_supports), so the binary runs on any x86-64. Summation
// order differs from Eigen's gemv and between the variants, by round-off only (a few ulp
// of each product). Within one machine the choice is fixed, so results do not depend on
// threads.
namespace vbi::coupling::kernels {

/// u[m] = c0[m] + s (c1[m] + s (c2[m] + s c3[m])) for m < n (Horner, one channel's row of
/// the bridge at its contact point), and in the same sweep dots[0..2] = u.d, u.v, u.a and,
/// when `slope`, dots[3] = (du/ds).d with du/ds = c1 + s (2 c2 + 3 s c3) (the deck slope's
/// product, per unit of s); dots[3] = 0 otherwise. dots[0..2] do not depend on `slope`.
/// (src/coupling/src/horner_kernels.cpp)
void horner_dots(int n, const double* c0, const double* c1, const double* c2, const double* c3,
                 double s, const double* d, const double* v, const double* a, double* u,
                 double* dots, bool slope = true);

/// One row for horner_dots_many: its coefficient vectors c[0..3], its s, where its U goes
/// (n values) and its four dots.
struct HornerRow {
  const double* c[4];
  double s;
  double* u;
  double* dots;
};

/// horner_dots for every row in one sweep over the modes, in chunks, so that each chunk of
/// d, v and a is read from cache once for all the rows. Each row's results are those of
/// horner_dots, bit for bit (the same sums in the same order).
void horner_dots_many(int n, int count, const HornerRow* rows, const double* d, const double* v,
                      const double* a, bool slope = true);

/// horner_dots_many for `members` sets of vectors (d[k], v[k], a[k]) on the same rows: the
/// lockstep realisations of one case, whose tyres stand at the same place in all of them.
/// Each row's U (into row.u) is evaluated once for all members; member k's four dots of row
/// r go to dots[4 (r members + k) + 0..3] (row.dots is not used). Each member's dots are,
/// bit for bit, those horner_dots_many gives for its own vectors (the same products summed
/// in the same order: only U's evaluation is shared).
/// `blocks` (optional): the same members' vectors already in the MemberBlocks layout (made by
/// load_free_blocks), read instead of d, v and a where member_blocks_apply(members).
void horner_dots_shared(int n, int count, const HornerRow* rows, int members,
                        const double* const* d, const double* const* v, const double* const* a,
                        double* dots, bool slope = true, const double* blocks = nullptr);

/// The lockstep sweep's layout of its members' vectors (issue 11): per block of eight modes
/// b < ceil(n / 8), member t's d, v and a side by side,
///   X[(3 members b + 3 t + q) 8 + l] = (d, v, a)[q][t][8 b + l], zero for 8 b + l >= n,
/// so that the sweep reads every member through one address as one stream. Only the AVX-512
/// sweep reads it, for groups of 2 to kMaxBlockMembers members (member_blocks_apply); the
/// pass that forms a0 lays it out (load_free_blocks) and the sweep's own copy is skipped.
constexpr int kMaxBlockMembers = 5;
bool member_blocks_apply(int members);
/// Doubles of the layout for n modes and `members` members (64-byte aligned storage).
inline long member_blocks_size(int n, int members) { return 24L * members * ((n + 7) / 8); }

/// load_free_acceleration for each of `members` runs (a0[t] from d[t] and v[t], bit for bit
/// as load_free_acceleration), and the same pass lays d[t], v[t] and a0[t] out in X as
/// MemberBlocks (member_blocks_apply(members) must hold; X of member_blocks_size doubles,
/// 64-byte aligned).
void load_free_blocks(int n, const double* dinv, const double* c, const double* k, int members,
                      const double* const* d, const double* const* v, double* const* a0, double* X);

/// a0[m] = -dinv[m] (c[m] v[m] + k[m] d[m]): the load-free modal acceleration.
void load_free_acceleration(int n, const double* dinv, const double* c, const double* k,
                            const double* d, const double* v, double* a0);

/// out[m] = a0[m] - dinv[m] sum_i w[i] U[i ld + m] (U column-major, nc columns).
void subtract_channel_loads(int n, int nc, const double* U, long ld, const double* w,
                            const double* dinv, const double* a0, double* out);

/// subtract_channel_loads for `members` sets of weights and load-free accelerations on the
/// same rows U (a lockstep group): out[k][m] = a0[k][m] - dinv[m] sum_i w[k][i] U[i ld + m].
/// Each block of U is read once for all members; each member's out is, bit for bit,
/// subtract_channel_loads' for its w[k] and a0[k].
void subtract_channel_loads_shared(int n, int nc, const double* U, long ld, int members,
                                   const double* const* w, const double* dinv,
                                   const double* const* a0, double* const* out);

/// t[4 p + q] = sum_m dinv[m] a_p[m] b_q[m] for p, q < 4: one 4 x 4 block of
/// X^T diag(dinv) Y from four columns a_p of X and four b_q of Y (n values each), in one
/// pass over the eight columns (sixteen accumulators).
void weighted_block(int n, const double* const* a, const double* const* b, const double* dinv,
                    double* t);

/// out[p ld + m] += sum_k c[4 k + p] rows[k][m] for p < 4, m < n: the four coefficient
/// vectors of a cubic from the rows of the DOFs it involves (each row read once, four
/// accumulators per mode).
void add_cubic_rows(int n, int nterms, const double* const* rows, const double* c, double* out,
                    long ld);

}  // namespace vbi::coupling::kernels
