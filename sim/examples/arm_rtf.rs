//! Prints `{"arm_rtf":…}` for the bare arm under the controller (20 simulated seconds).

fn main() {
    let m = hoi_sim::bench::arm_rtf(20.0);
    println!(
        "{{\"arm_rtf\":{:.2},\"sim_s\":{:.1},\"wall_s\":{:.3}}}",
        m.rtf(),
        m.sim_s,
        m.wall_s
    );
}
