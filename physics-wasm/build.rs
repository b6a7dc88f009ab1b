// Embeds every characters/*.json, challenges/*.json and worlds/*.json at build time, so adding a
// character, a challenge or a world is adding its file.
// Also writes tests/characters/*.json into a second file that only the integration tests include
// (`TEST_CHARACTERS`): characters the tests run over but the crate never ships.
use std::{env, fs, path::Path};

/// `const_name: &[(&str, &str)]` of (file stem, JSON) for every *.json in `dir`, sorted by stem
fn embed(dir: &Path, const_name: &str, doc: &str) -> String {
    println!("cargo:rerun-if-changed={}", dir.display());
    let mut names: Vec<String> = fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{} must exist: {e}", dir.display()))
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .filter_map(|p| p.file_stem().map(|s| s.to_string_lossy().into_owned()))
        .collect();
    names.sort();
    let mut code = format!("/// {doc}\npub const {const_name}: &[(&str, &str)] = &[\n");
    for n in &names {
        let path = dir.join(format!("{n}.json"));
        println!("cargo:rerun-if-changed={}", path.display());
        code.push_str(&format!("    ({n:?}, include_str!({:?})),\n", path.display().to_string()));
    }
    code.push_str("];\n");
    code
}

fn main() {
    let root = Path::new(&env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR")).to_path_buf();
    let out = Path::new(&env::var("OUT_DIR").expect("cargo sets OUT_DIR")).to_path_buf();
    let shipped = embed(&root.join("characters"), "CHARACTERS", "(name, JSON) of every embedded character, sorted by name");
    fs::write(out.join("characters.rs"), shipped).expect("write characters.rs");
    let challenges = embed(&root.join("challenges"), "CHALLENGES", "(id, JSON) of every embedded challenge, sorted by id");
    fs::write(out.join("challenges.rs"), challenges).expect("write challenges.rs");
    let worlds = embed(&root.join("worlds"), "WORLDS", "(id, JSON) of every embedded world, sorted by id");
    fs::write(out.join("worlds.rs"), worlds).expect("write worlds.rs");
    let tests = embed(&root.join("tests/characters"), "TEST_CHARACTERS", "(name, JSON) of every test-only character (tests/characters/*.json), sorted by name; never shipped");
    fs::write(out.join("test_characters.rs"), tests).expect("write test_characters.rs");
}
