//! `scenarios/README.md` documents every scenario key, only keys that exist, and the defaults
//! the code has.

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
    let text = "name = \"t\"\nlanders = 1\n[dynamics]\nmodel = \"rigid_body\"\n[impact]\n\
                [deploy]\nshape = \"points\"\npoints_m = [[0.0, 0.0]]\n\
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

/// The value of `key` (`a.b.c`) in a TOML table.
fn lookup<'a>(root: &'a toml::Value, key: &str) -> Option<&'a toml::Value> {
    key.split('.').try_fold(root, |v, k| v.get(k))
}

/// Split a default cell at the commas outside brackets: `[0, 0], 0, 5` -> `[0, 0]`, `0`, `5`.
fn split_top(cell: &str) -> Vec<String> {
    let (mut out, mut cur, mut depth) = (Vec::new(), String::new(), 0);
    for c in cell.chars() {
        match c {
            '[' => depth += 1,
            ']' => depth -= 1,
            ',' if depth == 0 => {
                out.push(cur.trim().to_string());
                cur.clear();
                continue;
            }
            _ => {}
        }
        cur.push(c);
    }
    out.push(cur.trim().to_string());
    out
}

fn same(doc: &toml::Value, code: &toml::Value) -> bool {
    match (doc, code) {
        (toml::Value::Integer(_) | toml::Value::Float(_), toml::Value::Integer(_) | toml::Value::Float(_)) => {
            let f = |v: &toml::Value| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)).unwrap();
            f(doc) == f(code)
        }
        (toml::Value::Array(a), toml::Value::Array(b)) => {
            a.len() == b.len() && a.iter().zip(b).all(|(x, y)| same(x, y))
        }
        _ => doc == code,
    }
}

#[test]
fn the_reference_table_gives_the_defaults_the_code_has() {
    let text = "name = \"t\"\n[dynamics]\nmodel = \"rigid_body\"\n[impact]\n";
    let canonical: toml::Value = Scenario::from_toml(text, "t.toml").unwrap().to_toml().parse().unwrap();
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/README.md")).unwrap();
    let mut checked = 0;
    for line in readme.lines().filter(|l| l.starts_with("| `")) {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        let keys: Vec<&str> = cells[1].split('`').skip(1).step_by(2).collect();
        if matches!(cells[2], "(required)" | "none" | "")
            || keys.iter().any(|k| k.contains("events") || k.contains("network"))
        {
            continue;
        }
        let docs = split_top(&cells[2].replace('`', ""));
        assert_eq!(
            docs.len(),
            keys.len(),
            "scenarios/README.md: {} gives {} defaults for {} keys",
            cells[1],
            docs.len(),
            keys.len()
        );
        for (k, d) in keys.iter().zip(&docs) {
            // an optional key is absent by default; the model is the one this test asks for
            let Some(code) = lookup(&canonical, k).filter(|_| *k != "dynamics.model") else { continue };
            let doc: toml::Value = format!("v = {d}")
                .parse::<toml::Table>()
                .map(|t| t["v"].clone())
                .unwrap_or_else(|e| panic!("scenarios/README.md: the default of `{k}` ({d}) is not a TOML value: {e}"));
            assert!(same(&doc, code), "scenarios/README.md: `{k}` defaults to {d}, the code to {code}");
            checked += 1;
        }
    }
    assert!(checked > 60, "{checked} defaults checked");
}
