use hopswarm_scenario::Scenario;
use hopswarm_sim::Sim;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let extra = args.get(1).cloned().unwrap_or_default().replace(';', "\n");
    for d in 2..=6 {
        for seed in 1..=3 {
            let text = format!("name = \"x\"\nseed = {seed}\n{extra}\n");
            let mut s = Scenario::from_toml(&text, "x").unwrap();
            s.planner.degree = d;
            let mut sim = Sim::new(&s, "x").unwrap();
            let mut row = vec![];
            let m = sim
                .run(|_, o| {
                    if o.metrics.step % 40 == 39 {
                        row.push(format!("{:.3}", o.metrics.coverage))
                    }
                })
                .unwrap();
            println!(
                "D={d} seed={seed} cov {:?} meandeg {:.2} mindeg {} comps {} settled {} hops {}",
                row, m.mean_degree, m.min_degree, m.components, m.landers_settled, m.hops
            );
        }
    }
}
