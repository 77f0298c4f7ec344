//! Prints the sizes of the loop's types (the README's footprint table).
#![allow(missing_docs)]
use core::mem::size_of;
fn main() {
    println!("Ins            {} bytes", size_of::<rins_core::ins::Ins>());
    println!(
        "Mechanisation  {} bytes",
        size_of::<rins_core::strapdown::Mechanisation>()
    );
    println!(
        "Subsamples     {} bytes",
        size_of::<rins_core::strapdown::Subsamples>()
    );
    println!(
        "Solution       {} bytes",
        size_of::<rins_core::ins::Solution>()
    );
    println!(
        "ImuSample      {} bytes",
        size_of::<rins_core::sensors::ImuSample>()
    );
}
