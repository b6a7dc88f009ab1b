//! The crate's modules import each other without cycles (Box2D's solver files do): each file can
//! be read knowing only the ones below it. Reads src/*.rs, so native only.
#![cfg(not(target_arch = "wasm32"))]

use std::collections::BTreeMap;
use std::path::PathBuf;

/// the source with line comments (and so doc comments) removed, which may name modules freely
fn code(text: &str) -> String {
    text.lines().map(|l| l.find("//").map_or(l, |i| &l[..i])).collect::<Vec<_>>().join("\n")
}

fn ident(s: &str) -> &str {
    let end = s.find(|c: char| !(c.is_ascii_alphanumeric() || c == '_')).unwrap_or(s.len());
    &s[..end]
}

/// The top-level names used after each `crate::`: `crate::a::b` gives a, `crate::{a, b::c}`
/// gives a and b.
fn crate_paths(code: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = code;
    while let Some(at) = rest.find("crate::") {
        rest = &rest[at + "crate::".len()..];
        let r = rest.trim_start();
        if let Some(group) = r.strip_prefix('{') {
            // the names at depth 0 of the brace group
            let mut depth = 0;
            let mut start = true;
            for (i, ch) in group.char_indices() {
                match ch {
                    '{' => depth += 1,
                    '}' if depth == 0 => break,
                    '}' => depth -= 1,
                    ',' if depth == 0 => start = true,
                    c if start && depth == 0 && (c.is_ascii_alphabetic() || c == '_') => {
                        out.push(ident(&group[i..]).to_string());
                        start = false;
                    }
                    _ => {}
                }
            }
        } else {
            out.push(ident(r).to_string());
        }
    }
    out
}

/// module → the modules it uses, for every src/*.rs but the crate root
fn graph(files: &[(String, String)]) -> BTreeMap<String, Vec<String>> {
    let modules: Vec<&String> = files.iter().map(|(m, _)| m).collect();
    files
        .iter()
        .map(|(m, text)| {
            let mut uses: Vec<String> = crate_paths(&code(text)).into_iter().filter(|u| u != m && modules.contains(&u)).collect();
            uses.sort();
            uses.dedup();
            (m.clone(), uses)
        })
        .collect()
}

/// A cycle, as the modules around it, if there is one.
fn find_cycle(g: &BTreeMap<String, Vec<String>>) -> Option<Vec<String>> {
    // 0 unvisited, 1 on the path, 2 done
    fn visit(m: &str, g: &BTreeMap<String, Vec<String>>, state: &mut BTreeMap<String, u8>, path: &mut Vec<String>) -> Option<Vec<String>> {
        state.insert(m.to_string(), 1);
        path.push(m.to_string());
        for n in g.get(m).into_iter().flatten() {
            match state.get(n).copied().unwrap_or(0) {
                1 => {
                    let from = path.iter().position(|p| p == n).unwrap_or(0);
                    let mut cycle = path[from..].to_vec();
                    cycle.push(n.clone());
                    return Some(cycle);
                }
                0 => {
                    if let Some(c) = visit(n, g, state, path) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        path.pop();
        state.insert(m.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for m in g.keys() {
        if state.get(m).copied().unwrap_or(0) == 0 {
            if let Some(c) = visit(m, g, &mut state, &mut Vec::new()) {
                return Some(c);
            }
        }
    }
    None
}

fn sources() -> Vec<(String, String)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files: Vec<(String, String)> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "rs"))
        .filter(|p| p.file_stem().is_some_and(|s| s != "lib"))
        .map(|p| (p.file_stem().unwrap().to_string_lossy().into_owned(), std::fs::read_to_string(&p).unwrap()))
        .collect();
    files.sort();
    files
}

#[test]
fn the_modules_import_each_other_without_cycles() {
    let files = sources();
    assert!(files.len() >= 10, "found only {} modules in src/", files.len());
    let g = graph(&files);
    for (m, uses) in &g {
        println!("{m} → {}", uses.join(", "));
    }
    // the scan must see the edges that are there, or an empty graph would pass
    assert!(g["step"].contains(&"solve".to_string()) && g["sim"].contains(&"spec".to_string()), "the scan missed imports: {g:?}");
    if let Some(cycle) = find_cycle(&g) {
        panic!("the modules import each other in a cycle: {}", cycle.join(" → "));
    }
}

#[test]
fn the_cycle_check_finds_a_cycle() {
    let files = [
        ("a".to_string(), "use crate::b::X; // crate::c in a comment is no edge".to_string()),
        ("b".to_string(), "use crate::{model::Y, c};".to_string()),
        ("c".to_string(), "fn f() { crate::a::g() }".to_string()),
        ("model".to_string(), String::new()),
    ];
    let g = graph(&files);
    assert_eq!(g["a"], ["b"]);
    assert_eq!(g["b"], ["c", "model"]);
    assert_eq!(find_cycle(&g).unwrap(), ["a", "b", "c", "a"]);
}
