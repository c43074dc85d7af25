use shlab::probe::*;
fn main() {
    for layout in Layout::ALL { for n in [32usize, 64, 128] {
        let (w,h)=layout.image_size(n);
        let p=Probe::from_pixels("c",layout,w,h,vec![[1.0;3];w*h]).unwrap();
        let c=shlab::project::project(&p,8);
        let mut worst=(0.0f64,0usize); let mut worst_nonzonal=0.0f64;
        for (k,v) in c.iter().enumerate().skip(1){ let (_,m)=shlab::sh::band_and_m(k); if v[0].abs()>worst.0{worst=(v[0].abs(),k)} if m!=0 {worst_nonzonal=worst_nonzonal.max(v[0].abs())}}
        println!("{layout:?} n={n} L00err={:e} worst={:e} at k={} nonzonal={:e}", c[0][0]-(4.0*std::f64::consts::PI).sqrt(), worst.0, worst.1, worst_nonzonal);
    }}
}
