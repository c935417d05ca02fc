fn main() {
    let a: Vec<String> = std::env::args().collect();
    let text = std::fs::read_to_string(&a[1]).unwrap();
    let opts = sdl::ParseOptions { max_tokens: a[2].parse().unwrap(), max_memory: 256 << 20, ..Default::default() };
    let t = std::time::Instant::now();
    match sdl::parse_str("x.pov", &text, &opts) {
        Ok(p) => println!("ok warnings {} objects {}", p.warnings.len(), p.scene.objects.len()),
        Err(f) => println!("err {} warnings {}", f.error.message, f.warnings.len()),
    }
    println!("{:?}", t.elapsed());
}
