//! scratch
use janus_series::*;
fn main() {
    for chi in [-0.5, 0.0, 0.3, 0.8] {
        let b = JanusBalance::new(chi).unwrap();
        let bi = b.b_integral();
        let v: Vec<String> = [100, 400, 1000, 4000, 8000]
            .iter()
            .map(|&n| format!("{:.2e}", b.b_series(n) - bi.value))
            .collect();
        println!(
            "chi={chi} B={:.16} ± {:.1e}: B9_N - B for N=100,400,1000,4000,8000: {:?}",
            bi.value, bi.err_bound, v
        );
    }
}
