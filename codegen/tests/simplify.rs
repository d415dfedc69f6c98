//! The simplifier's canonical forms, one rewrite per test, as inline snapshots.

use gangway_codegen::Scratch;

fn canonical(text: &str) -> String {
    Scratch::parse(text, &["x", "y", "z", "a", "b"], &["d", "e"]).expect("parses").text()
}

#[test]
fn like_terms_collect() {
    insta::assert_snapshot!(canonical("x + 2.0 * x - y + y"), @"3*x");
}

#[test]
fn like_powers_collect() {
    insta::assert_snapshot!(canonical("x * y * x / y"), @"x^2");
}

#[test]
fn constants_fold() {
    insta::assert_snapshot!(canonical("2.0 * 3.0 + 0.5 * 4.0 - x * 0.0"), @"8");
}

#[test]
fn products_distribute_over_sums() {
    insta::assert_snapshot!(canonical("(x + y) * (x - y)"), @"x^2 - y^2");
}

#[test]
fn sine_squared_plus_cosine_squared_is_one() {
    insta::assert_snapshot!(canonical("x.sin().powi(2) + x.cos().powi(2)"), @"1");
}

#[test]
fn sine_squared_is_written_through_the_cosine() {
    insta::assert_snapshot!(canonical("a * x.sin() * x.sin()"), @"a - a*cos(x)^2");
}

#[test]
fn rotation_identity_inside_a_product() {
    // (cos x·cos y)² + (cos x·sin y)² + sin² x = 1: the squared norm of e_arm.
    insta::assert_snapshot!(
        canonical("(x.cos() * y.cos()).powi(2) + (x.cos() * y.sin()).powi(2) + x.sin().powi(2)"),
        @"1"
    );
}

#[test]
fn square_root_squared_is_its_argument() {
    insta::assert_snapshot!(canonical("(x + y).sqrt().powi(2)"), @"x + y");
}

#[test]
fn reciprocal_of_a_square_root_keeps_one_root() {
    insta::assert_snapshot!(canonical("1.0 / (x + y).sqrt().powi(3)"), @"(x + y)^(-1)*sqrt(x + y)^(-1)");
}

#[test]
fn cosine_is_even_and_sine_is_odd() {
    insta::assert_snapshot!(canonical("(-x).cos() + (-x).sin()"), @"cos(x) - sin(x)");
}

#[test]
fn instantaneous_coordinates_are_truncated_to_second_order() {
    // sin δ → δ, cos δ → 1 − δ²/2, and products of three local coordinates vanish.
    insta::assert_snapshot!(canonical("d.sin() + d.cos() + d * e * d"), @"-0.5*d^2 + d + 1");
}

#[test]
fn reciprocal_of_a_sum_pulls_out_its_common_factor() {
    insta::assert_snapshot!(canonical("1.0 / (2.0 * x * a + 2.0 * x * b)"), @"0.5*(a + b)^(-1)*x^(-1)");
}

#[test]
fn derivative_of_a_product_with_a_function() {
    let mut s = Scratch::parse("x * (x * y).sin()", &["x", "y"], &[]).expect("parses");
    insta::assert_snapshot!(s.derivative("x"), @"cos(x*y)*x*y + sin(x*y)");
}

#[test]
fn derivative_of_a_square_root() {
    let mut s = Scratch::parse("(x.powi(2) + y).sqrt()", &["x", "y"], &[]).expect("parses");
    insta::assert_snapshot!(s.derivative("x"), @"sqrt(x^2 + y)^(-1)*x");
}

#[test]
fn derivative_of_atan2() {
    // d/dx atan2(y, x) = −y / (x² + y²)
    let mut s = Scratch::parse("y.atan2(x)", &["x", "y"], &[]).expect("parses");
    insta::assert_snapshot!(s.derivative("x"), @"-(x^2 + y^2)^(-1)*y");
}

#[test]
fn derivative_of_tan_and_asin() {
    let mut s = Scratch::parse("x.tan() + x.asin()", &["x"], &[]).expect("parses");
    insta::assert_snapshot!(s.derivative("x"), @"sqrt(-x^2 + 1)^(-1) + tan(x)^2 + 1");
}
