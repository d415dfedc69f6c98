fn main() {
    let path = std::env::args().nth(1).unwrap();
    for eq in gangway_codegen::derive_model(std::path::Path::new(&path), &path).unwrap() {
        let m = gangway_codegen::generate(&eq).unwrap();
        for f in &m.statistics {
            println!("{} {} {} (expanded {})", m.module, f.name, f.emitted.total(), f.expanded.total());
        }
    }
}
