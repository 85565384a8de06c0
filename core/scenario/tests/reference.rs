//! `scenarios/README.md` documents every scenario key, and only keys that exist.

use hopswarm_scenario::Scenario;

fn flatten(prefix: &str, v: &toml::Value, out: &mut Vec<String>) {
    match v {
        toml::Value::Table(t) => {
            for (k, v) in t {
                let key = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
                flatten(&key, v, out);
            }
        }
        _ => out.push(prefix.to_string()),
    }
}

#[test]
fn the_reference_table_lists_exactly_the_scenario_keys() {
    // every optional table present, so its keys are listed too
    let text = "name = \"t\"\n[dynamics]\nmodel = \"rigid_body\"\n[impact]\n\
                [[faults.events]]\nkind = \"radio\"\nlander = 0\nstep = 0\n\
                [[faults.network]]\nkind = \"partition\"\nhost = 0\nstep = 0\n";
    let canonical = Scenario::from_toml(text, "t.toml").unwrap().to_toml();
    let mut keys = Vec::new();
    flatten("", &canonical.parse::<toml::Value>().unwrap(), &mut keys);
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/README.md")).unwrap();
    let documented: Vec<String> = readme
        .lines()
        .filter(|l| l.starts_with("| `"))
        .flat_map(|l| {
            let first = l.split('|').nth(1).unwrap_or("");
            first.split('`').skip(1).step_by(2).map(str::to_string).collect::<Vec<_>>()
        })
        .collect();
    for k in &keys {
        assert!(documented.contains(k), "scenarios/README.md does not document `{k}`");
    }
    for d in &documented {
        assert!(keys.contains(d), "scenarios/README.md documents `{d}`, which is not a scenario key");
    }
}
