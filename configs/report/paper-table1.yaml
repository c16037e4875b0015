# Table 1 of the paper (../shared/paper/mrtl-eco-driving.tex beside the checkout, "Performance
# comparison of MRTL with other baselines for eco-driving at 20% and 100% AV penetration"):
# change versus the IDM baseline in percent, over the 1200 scenarios of the paper's suite. The paper does not say
# whether it averaged per-scenario changes or pooled the values first.
source: "Jayawardana et al., Generalizing Cooperative Eco-driving via Multi-residual Task Learning, Table 1"
methods:
  mtl:
    p20: {co2: 64.08, speed: -27.70, throughput: -34.70}
    p100: {co2: 95.86, speed: -30.87, throughput: -68.11}
  nominal:
    p20: {co2: 13.13, speed: -21.11, throughput: -30.07}
    p100: {co2: -25.09, speed: 11.72, throughput: -3.90}
  mrtl:
    p20: {co2: -13.95, speed: 12.35, throughput: 7.95}
    p100: {co2: -29.09, speed: 17.10, throughput: 5.72}
