use hopswarm_scenario::Scenario;
use hopswarm_sim::Sim;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let extra = args.get(1).cloned().unwrap_or_default().replace(';', "\n");
    let text = format!("name = \"x\"\nsteps = 600\n{extra}\n");
    let s = Scenario::from_toml(&text, "x").unwrap();
    let mut sim = Sim::new(&s, "x").unwrap();
    let mut prev = sim.positions();
    while !sim.is_done() {
        let o = sim.step();
        let p = sim.positions();
        let d: Vec<f64> =
            p.iter().zip(&prev).map(|(a, b)| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()).collect();
        let mean = d.iter().sum::<f64>() / d.len() as f64;
        let max = d.iter().cloned().fold(0.0, f64::max);
        if o.metrics.step % 50 == 0 {
            println!(
                "step {} cov {:.3} mindeg {} mean move {:.4} max {:.4} settled {}",
                o.metrics.step, o.metrics.coverage, o.metrics.min_degree, mean, max, o.metrics.landers_settled
            );
        }
        prev = p;
    }
}
