//! Prints `{"arm_rtf":…,"pour_s":…,"approach_grab_idle_rtf":…}`: the bare arm under the
//! controller (20 simulated seconds), the wall time of one 400-ball pour, and the default
//! scenario with an idle arm. `hoi-bt bench sim` is to report the first two.

fn main() {
    let arm = hoi_sim::bench::arm_rtf(20.0);
    let scene = match hoi_sim::bench::scenario_rtf("approach-grab", 0) {
        Ok(m) => m.rtf(),
        Err(e) => {
            eprintln!("scenario failed: {e}");
            std::process::exit(1);
        }
    };
    match hoi_sim::bench::pour_s() {
        Ok((pour_s, outcome)) => println!(
            "{{\"arm_rtf\":{:.2},\"pour_s\":{:.3},\"poured\":{},\"in_cup\":{},\"approach_grab_idle_rtf\":{:.2}}}",
            arm.rtf(),
            pour_s,
            outcome.poured(),
            outcome.in_cup,
            scene
        ),
        Err(e) => {
            eprintln!("pour failed: {e}");
            std::process::exit(1);
        }
    }
}
