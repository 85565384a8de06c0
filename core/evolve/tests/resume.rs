//! A run stopped at any generation and continued from its checkpoint (the population and the
//! random stream's position, through JSON) ends with the same bits as a run never stopped.

use hopswarm_evolve::problems::Zdt;
use hopswarm_evolve::{
    BinaryCrossover, BinaryGenetics, BitMutation, Bits, Nsga2, Nsga2Config, Population, Problem, RealGenetics,
};

/// A bit-string problem: two objectives of the ones in each half.
struct Halves;

impl Problem for Halves {
    type Genome = Bits;
    fn objectives(&self) -> usize {
        2
    }
    fn evaluate(&self, g: &Bits) -> Vec<f64> {
        let half = g.len() / 2;
        let ones = |b: &[bool]| b.iter().filter(|&&x| x).count() as f64;
        vec![ones(&g.0[..half]) + 0.1 * ones(&g.0[half..]), ones(&g.0[half..]) - 0.01 * ones(&g.0[..half])]
    }
}

#[test]
fn a_real_coded_run_continued_from_any_generation_through_json_ends_with_the_same_bits() {
    let problem = Zdt::zdt1(12);
    let genetics = RealGenetics::pymoo_defaults(vec![(0.0, 1.0); 12]);
    let cfg = Nsga2Config { population: 16, generations: 9, seed: 5, eliminate_duplicates: true };
    let mut checkpoints: Vec<String> = Vec::new();
    let whole = Nsga2::new(&problem, &genetics, cfg).unwrap().run_from(None, |pop, pos| {
        checkpoints.push(serde_json::to_string(&(pop, pos.to_string())).unwrap());
    });
    assert_eq!(checkpoints.len(), 10);
    for (k, text) in checkpoints.iter().enumerate() {
        let (pop, pos): (Population<Vec<f64>>, String) = serde_json::from_str(text).unwrap();
        assert_eq!(pop.generation, k);
        let resumed =
            Nsga2::new(&problem, &genetics, cfg).unwrap().resume(pos.parse().unwrap()).run_from(Some(pop), |_, _| {});
        assert!(resumed == whole, "continued from generation {k}: another final population");
    }
}

#[test]
fn a_binary_run_with_infinite_crowding_distances_resumes_exactly() {
    let genetics =
        BinaryGenetics::new(16, BinaryCrossover::SinglePoint, 0.8, BitMutation::OneBitPerIndividual(0.2)).unwrap();
    let cfg = Nsga2Config { population: 10, generations: 6, seed: 11, eliminate_duplicates: true };
    let mut at3 = None;
    let whole = Nsga2::new(&Halves, &genetics, cfg).unwrap().run_from(None, |pop, pos| {
        if pop.generation == 3 {
            at3 = Some(serde_json::to_string(&(pop, pos.to_string())).unwrap());
        }
    });
    let text = at3.unwrap();
    let (pop, pos): (Population<Bits>, String) = serde_json::from_str(&text).unwrap();
    assert!(pop.members.iter().any(|m| m.crowding.is_infinite()), "the front's extremes are infinitely crowded");
    let resumed =
        Nsga2::new(&Halves, &genetics, cfg).unwrap().resume(pos.parse().unwrap()).run_from(Some(pop), |_, _| {});
    assert!(resumed == whole);
    // another position of the stream gives another run
    let (pop, pos): (Population<Bits>, String) = serde_json::from_str(&text).unwrap();
    let off = Nsga2::new(&Halves, &genetics, cfg)
        .unwrap()
        .resume(pos.parse::<u128>().unwrap() + 1)
        .run_from(Some(pop), |_, _| {});
    assert!(off != whole);
}
