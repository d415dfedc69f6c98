fn main() {
    let path = std::env::args().nth(1).unwrap();
    for eq in gangway_codegen::derive_model(std::path::Path::new(&path), &path).unwrap() {
        for (c, q) in eq.coordinates.iter().zip(&eq.generalized_forces) {
            println!("Q[{}] = {}", c.name, eq.arena.display(*q));
        }
        println!("T = {}", eq.arena.display(eq.kinetic_energy));
    }
}
