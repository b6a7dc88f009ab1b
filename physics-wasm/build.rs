// Embeds every characters/*.json at build time, so adding a character is adding its file.
use std::{env, fs, path::Path};

fn main() {
    let dir = Path::new(&env::var("CARGO_MANIFEST_DIR").unwrap()).join("characters");
    println!("cargo:rerun-if-changed={}", dir.display());
    let mut names: Vec<String> = fs::read_dir(&dir)
        .expect("physics-wasm/characters must exist")
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let mut code = String::from("/// (name, JSON) of every embedded character, sorted by name\npub const CHARACTERS: &[(&str, &str)] = &[\n");
    for n in &names {
        println!("cargo:rerun-if-changed={}", dir.join(format!("{n}.json")).display());
        code.push_str(&format!("    ({n:?}, include_str!({:?})),\n", dir.join(format!("{n}.json")).display().to_string()));
    }
    code.push_str("];\n");
    fs::write(Path::new(&env::var("OUT_DIR").unwrap()).join("characters.rs"), code).unwrap();
}
