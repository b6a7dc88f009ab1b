//! The velocity solve's factorisations, LU (with sliding rows) and Cholesky (without): a fresh
//! factorisation and a re-solve with its factors (the step's correction for ∂T/∂q) both solve
//! A x = b, the LU with row exchanges, at every size the step uses.

use physics_wasm::dynamics::{lu_resolve, lu_solve, spd_resolve, spd_solve};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

const N: usize = 14;

/// a deterministic unsymmetric matrix whose leading entry is zero, so the first column must pivot
fn matrix(n: usize, seed: u64) -> [[f64; N]; N] {
    let mut state = seed;
    let mut next = || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let mut a = [[0.0; N]; N];
    for (i, row) in a.iter_mut().enumerate().take(n) {
        for (j, x) in row.iter_mut().enumerate().take(n) {
            *x = next() + if i == j { 2.0 } else { 0.0 };
        }
    }
    a[0][0] = 0.0;
    a
}

fn residual(a: &[[f64; N]; N], n: usize, x: &[f64; N], b: &[f64; N]) -> f64 {
    (0..n).map(|i| ((0..n).map(|j| a[i][j] * x[j]).sum::<f64>() - b[i]).abs()).fold(0.0, f64::max)
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn a_re_solve_with_the_factors_solves_a_new_right_hand_side() {
    // 6, 9 and 11 are the unrolled sizes (Luxo, the biped, the cat); 7 and 14 take the general loop
    for n in [6, 7, 9, 11, 14] {
        let a = matrix(n, n as u64);
        let mut b = [0.0; N];
        let mut c = [0.0; N];
        for i in 0..n {
            b[i] = 1.0 + i as f64;
            c[i] = (i as f64 * 0.7).sin();
        }
        let (mut lu, mut x, mut piv) = (a, b, [0usize; N]);
        lu_solve(&mut lu, n, &mut x, &mut piv).unwrap();
        assert!(piv[0] != 0, "n = {n}: the zero leading entry should have been pivoted away");
        assert!(residual(&a, n, &x, &b) < 1e-12, "n = {n}: the fresh solve's residual is {}", residual(&a, n, &x, &b));
        let mut y = c;
        lu_resolve(&lu, n, &mut y, &piv);
        assert!(residual(&a, n, &y, &c) < 1e-12, "n = {n}: the re-solve's residual is {}", residual(&a, n, &y, &c));
        // the same as factorising afresh for that right-hand side, to rounding
        let (mut lu2, mut z, mut piv2) = (a, c, [0usize; N]);
        lu_solve(&mut lu2, n, &mut z, &mut piv2).unwrap();
        assert_eq!(piv, piv2);
        for i in 0..n {
            assert!((y[i] - z[i]).abs() < 1e-12, "n = {n}, x[{i}]: {} against {}", y[i], z[i]);
        }
    }
}

/// a deterministic symmetric positive definite matrix BᵀB + I, its upper triangle left as garbage
/// (NaN) to show that the Cholesky path reads the lower one only
fn spd(n: usize, seed: u64) -> ([[f64; N]; N], [[f64; N]; N]) {
    let b = matrix(n, seed);
    let mut a = [[0.0; N]; N];
    for i in 0..n {
        for j in 0..n {
            a[i][j] = (0..n).map(|k| b[k][i] * b[k][j]).sum::<f64>() + if i == j { 1.0 } else { 0.0 };
        }
    }
    let mut lower = a;
    for (i, row) in lower.iter_mut().enumerate().take(n) {
        for x in row.iter_mut().take(n).skip(i + 1) {
            *x = f64::NAN;
        }
    }
    (a, lower)
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn the_symmetric_solve_and_its_re_solve_read_the_lower_triangle_and_solve_a_new_right_hand_side() {
    for n in [6, 7, 9, 11, 14] {
        let (a, lower) = spd(n, 100 + n as u64);
        let mut b = [0.0; N];
        let mut c = [0.0; N];
        for i in 0..n {
            b[i] = 1.0 + i as f64;
            c[i] = (i as f64 * 0.7).cos();
        }
        let (mut l, mut x) = (lower, b);
        spd_solve(&mut l, n, &mut x).unwrap();
        assert!(residual(&a, n, &x, &b) < 1e-12, "n = {n}: the fresh solve's residual is {}", residual(&a, n, &x, &b));
        let mut y = c;
        spd_resolve(&l, n, &mut y);
        assert!(residual(&a, n, &y, &c) < 1e-12, "n = {n}: the re-solve's residual is {}", residual(&a, n, &y, &c));
        // the LU of the full matrix gives the same rates, to rounding
        let (mut lu, mut z, mut piv) = (a, c, [0usize; N]);
        lu_solve(&mut lu, n, &mut z, &mut piv).unwrap();
        for i in 0..n {
            assert!((y[i] - z[i]).abs() < 1e-12, "n = {n}, x[{i}]: {} against {}", y[i], z[i]);
        }
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn a_matrix_that_is_not_positive_definite_is_refused_by_the_symmetric_solve() {
    let n = 9;
    let (_, mut l) = spd(n, 7);
    l[4][4] = -1.0;
    let mut x = [1.0; N];
    let err = spd_solve(&mut l, n, &mut x).unwrap_err();
    assert!(err.contains("not positive definite") && err.contains("pivot 4"), "{err}");
}
