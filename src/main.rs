fn main() {
    std::process::exit(tiltpad::cli::run(std::env::args_os()));
}
