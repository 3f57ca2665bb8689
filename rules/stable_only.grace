# rules/stable_only.grace — stability alone (the first row of the paper's criteria ablation).
hierarchy stable_only

criterion stable = stability.net()

priority 1: stable
