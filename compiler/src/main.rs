fn main() {
    println!("lfoc {}", env!("CARGO_PKG_VERSION"));
}
