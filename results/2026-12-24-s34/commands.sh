# Session 34 commands (2-core CPU dev machine, no device)
cd results/2026-12-24-s34/oracle
# The ceiling probe: one-step lookahead in the true simulator over the bundled policy's candidates (held-out objects, seed 1)
for t in multi-push-random multi-push-fixed; do OMP_NUM_THREADS=1 ../../../.venv/bin/python lookahead.py $t 40 1 la6_${t}_seed1 6; done
# Ranker data: the same lookahead on the training objects, seeds 101 and 102, 150 episodes each, with the dump
for s in 101 102; do DUMP=1 OMP_NUM_THREADS=1 ../../../.venv/bin/python lookahead.py multi-push-random 150 $s data/train_mpr_seed$s 6 0 train; done
# The same ceiling on seed 0 (the report's seed) and on the flip task (seed 1)
for t in multi-push-random multi-push-fixed; do OMP_NUM_THREADS=1 ../../../.venv/bin/python lookahead.py $t 40 0 la6_${t}_seed0 6; done
OMP_NUM_THREADS=1 ../../../.venv/bin/python lookahead.py box-flip-push 40 1 la6_box-flip-push_seed1 6
# Is the outcome a property of the state? Each candidate also run with the object moved 2 mm / turned 1 deg (and 5 mm / 3 deg)
OMP_NUM_THREADS=1 ../../../.venv/bin/python predictability.py multi-push-random 12 1 pred_mpr_seed1.jsonl 2 0.002 1.0
OMP_NUM_THREADS=1 ../../../.venv/bin/python predictability.py multi-push-random 12 1 pred_mpr_seed1_5mm.jsonl 2 0.005 3.0
../../../.venv/bin/python pred_summary.py pred_mpr_seed1.jsonl; ../../../.venv/bin/python pred_summary.py pred_mpr_seed1_5mm.jsonl
# More ranker data on the training objects, the policy's own path, squashed meshes as in training (stopped after 105 episodes)
DUMP=1 ADVANCE=own TASK_SET="mesh_height_scale=0.4,1.0" OMP_NUM_THREADS=1 ../../../.venv/bin/python lookahead.py multi-push-random 220 103 data/own_mpr_seed103 6 0 train
# Rankers (held-out episodes of the training objects): the hand-made-feature MLP, v1 (seeds 101-102) and v2 (all three)
OMP_NUM_THREADS=1 ../../../.venv/bin/python rank_features.py rank_features_v1.pt 60 data/train_mpr_seed101.npz data/train_mpr_seed102.npz
for L in list mse; do LOSS=$L OMP_NUM_THREADS=1 ../../../.venv/bin/python rank_features.py rank_features_v2_$L.pt 60 data/train_mpr_seed101.npz data/train_mpr_seed102.npz data/own_mpr_seed103.npz; done
# the bundled critic copied and fitted (listwise, all layers; MSE, first head only)
LOSS=list OMP_NUM_THREADS=1 ../../../.venv/bin/python rank_train.py rank_critic_list.pt 15 data/train_mpr_seed101.npz data/train_mpr_seed102.npz data/own_mpr_seed103.npz
LOSS=mse FREEZE=1 LR=1e-3 OMP_NUM_THREADS=1 ../../../.venv/bin/python rank_train.py rank_critic_mse.pt 15 data/train_mpr_seed101.npz data/train_mpr_seed102.npz data/own_mpr_seed103.npz
# Acting with a ranker over the same candidates (deployable: observation only), held-out objects, seed 1
for t in multi-push-random multi-push-fixed; do OMP_NUM_THREADS=1 ../../../.venv/bin/python ranked.py $t 40 1 rk1_${t}_seed1 rank_features_v1.pt ranker; done
for t in multi-push-random multi-push-fixed; do OMP_NUM_THREADS=1 ../../../.venv/bin/python ranked.py $t 40 1 rk2_${t}_seed1 rank_features_v2_list.pt ranker; done
cd ../../..
# The ceiling as shipped (legmanip 0.1.34's `legmanip lookahead`), reproducing the probe's seed-1 multi-push-random run
.venv/bin/legmanip lookahead --task multi-push-random --episodes 40 --seed 1 --json --out results/2026-12-24-s34/lookahead/multi-push-random_seed1.json --progress
# The ceiling on seed 2, and with 12 pairs on seed 1
for t in multi-push-random multi-push-fixed; do OMP_NUM_THREADS=1 .venv/bin/legmanip lookahead --task $t --episodes 40 --seed 2 --json --out results/2026-12-24-s34/lookahead/${t}_seed2.json; done
OMP_NUM_THREADS=1 .venv/bin/legmanip lookahead --task multi-push-random --episodes 40 --seed 1 --pairs 12 --json --out results/2026-12-24-s34/lookahead/multi-push-random_seed1_pairs12.json
