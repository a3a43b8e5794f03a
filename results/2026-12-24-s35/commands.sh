# Session 35 (2026-12-24): every command, run from results/2026-12-24-s35/dagger with the repo's .venv.
R=../../2026-12-24-s34/oracle/rank_features_v2_list.pt
# Round 1: the v2 ranker acting, every candidate labelled by the lookahead
OMP_NUM_THREADS=1 python dagger.py multi-push-random 40 1 test $R diag_v2_mpr_seed1
OMP_NUM_THREADS=1 python dagger.py multi-push-fixed 100 105 train $R data/v2_mpf_train_seed105
OMP_NUM_THREADS=1 python dagger.py multi-push-random 120 104 train $R data/v2_mpr_train_seed104
# The v3 ranker (more geometry; object-held-out folds) on s34's data, with and without a 10 cm win bonus
D=../../2026-12-24-s34/oracle/data
for b in 0 10; do WIN_BONUS_CM=$b OMP_NUM_THREADS=1 python rank_v3.py rank_v3_s34data_b$b.pt 60 $D/train_mpr_seed101 $D/train_mpr_seed102 $D/own_mpr_seed103 > rank_v3_s34data_b$b.log; done
LABELS=0 OMP_NUM_THREADS=1 python dagger.py multi-push-random 40 1 test rank_v3_s34data_b10.pt ev_v3b10_mpr_seed1
LABELS=0 OMP_NUM_THREADS=1 python dagger.py multi-push-fixed 40 1 test rank_v3_s34data_b10.pt ev_v3b10_mpf_seed1
# (the two round-1 collections above were stopped after 72 and 28 episodes, to record dead ends from here on;
#  each .npz holds every episode it finished)
# Round 2: the v3 ranker acting, dead ends recorded (cand_next_options)
OMP_NUM_THREADS=1 python dagger.py multi-push-fixed 80 106 train rank_v3_s34data_b10.pt data/v3_mpf_train_seed106
OMP_NUM_THREADS=1 python dagger.py multi-push-random 80 107 train rank_v3_s34data_b10.pt data/v3_mpr_train_seed107
WALK=1 LABELS=0 OMP_NUM_THREADS=1 python dagger.py multi-push-random 40 1 test rank_v3_s34data_b10.pt ev_v3b10walk_mpr_seed1
# Round-2 data, converted for legmanip rerank fit (with s34's and round 1's)
python to_package.py data/pkg ../../2026-12-24-s34/oracle/data/train_mpr_seed101 ../../2026-12-24-s34/oracle/data/train_mpr_seed102 ../../2026-12-24-s34/oracle/data/own_mpr_seed103 data/v2_mpr_train_seed104 data/v2_mpf_train_seed105 data/v3_mpf_train_seed106 data/v3_mpr_train_seed107
P2=data/pkg; for de in 0 5; do OMP_NUM_THREADS=1 python -m legmanip rerank fit --data $P2/train_mpr_seed101.npz $P2/train_mpr_seed102.npz $P2/own_mpr_seed103.npz $P2/v2_mpr_train_seed104.npz $P2/v2_mpf_train_seed105.npz $P2/v3_mpf_train_seed106.npz $P2/v3_mpr_train_seed107.npz --dead-end 0.0$de --out ranker_r2_de$de.pt > ranker_r2_de$de.log 2> ranker_r2_de$de.folds.log; done
# Seed-1 screens of both (legmanip eval --rerank)
for de in 0 5; do for t in multi-push-random multi-push-fixed; do OMP_NUM_THREADS=1 python -m legmanip eval --task $t --method ours --episodes 40 --seed 1 --rerank ranker_r2_de$de.pt --json --out evals/r2de${de}_${t}_seed1.json; done; done
for s in 0 2; do for t in multi-push-random multi-push-fixed; do OMP_NUM_THREADS=1 python -m legmanip eval --task $t --method ours --episodes 40 --seed $s --rerank ranker_r2_de0.pt --json --out evals/r2de0_${t}_seed$s.json; done; done
OMP_NUM_THREADS=1 python -m legmanip rerank collect --task multi-push-fixed --episodes 60 --seed 108 --ranker ranker_r2_de0.pt --out data/pkg/r3_mpf_train_seed108.npz --progress > data/r3_mpf_train_seed108.json
# A cautious ensemble of five (seeds 0-4 on the round-2 data): override the pick only where another candidate's
# mean - spread beats the pick's mean
OMP_NUM_THREADS=1 python ensemble.py fit 5 ens_r2 $P2/train_mpr_seed101.npz $P2/train_mpr_seed102.npz $P2/own_mpr_seed103.npz $P2/v2_mpr_train_seed104.npz $P2/v2_mpf_train_seed105.npz $P2/v3_mpf_train_seed106.npz $P2/v3_mpr_train_seed107.npz
for t in multi-push-fixed multi-push-random; do for s in 1 0 2; do OMP_NUM_THREADS=1 python ensemble.py eval $t $s evals/ens5_${t}_seed$s.json ens_r2_0.pt ens_r2_1.pt ens_r2_2.pt ens_r2_3.pt ens_r2_4.pt >> evals/ens5_${t}.log; done; done
# Confirmation on seeds 3 and 4 (fresh: no chooser was screened on them; bundled baselines from s32/push-line)
for t in multi-push-random multi-push-fixed; do for s in 3 4; do OMP_NUM_THREADS=1 python ensemble.py eval $t $s evals/ens5_${t}_seed$s.json ens_r2_0.pt ens_r2_1.pt ens_r2_2.pt ens_r2_3.pt ens_r2_4.pt >> evals/ens5_${t}.log; done; done
python compare.py "evals/r2de0_{task}_seed{seed}.json"; python compare.py "evals/ens5_{task}_seed{seed}.json"
python compare.py "evals/ens5_{task}_seed{seed}.json" 0,1,2,3,4 > ens5_vs_bundled.txt; python compare.py "evals/ens5_{task}_seed{seed}.json" 3,4 >> ens5_vs_bundled.txt
python compare.py "evals/r2de0_{task}_seed{seed}.json" > r2de0_vs_bundled.txt
# The shipped ensemble: legmanip rerank fit on the same seven files, five members (its weights equal ens_r2_{0..4}.pt)
OMP_NUM_THREADS=1 python -m legmanip rerank fit --data $P2/train_mpr_seed101.npz $P2/train_mpr_seed102.npz $P2/own_mpr_seed103.npz $P2/v2_mpr_train_seed104.npz $P2/v2_mpf_train_seed105.npz $P2/v3_mpf_train_seed106.npz $P2/v3_mpr_train_seed107.npz --members 5 --out ../../../integration/src/legmanip/checkpoints/rankers/multi-push-random__ours.pt > bundled_fit.json 2> bundled_fit.folds.log
# It through legmanip eval --rerank bundled: the same 40 outcomes as ens5 seed 3
OMP_NUM_THREADS=1 python -m legmanip eval --task multi-push-random --method ours --episodes 40 --seed 3 --rerank bundled --json --out evals/bundled_rerank_multi-push-random_seed3.json
# PyBullet, seed 0: the bundled policy and the same with the bundled ranker (run from results/2026-12-24-s35)
for t in multi-push-random multi-push-fixed; do OMP_NUM_THREADS=1 python -m legmanip eval --task $t --method ours --sim pybullet --episodes 40 --seed 0 --json --out pybullet/bundled_${t}_seed0.json; done
for t in multi-push-random multi-push-fixed; do OMP_NUM_THREADS=1 python -m legmanip eval --task $t --method ours --sim pybullet --episodes 40 --seed 0 --rerank bundled --json --out pybullet/rerank_${t}_seed0.json; done
OMP_NUM_THREADS=1 python -m legmanip rerank fit --data $P2/train_mpr_seed101.npz $P2/train_mpr_seed102.npz $P2/own_mpr_seed103.npz $P2/v2_mpr_train_seed104.npz $P2/v2_mpf_train_seed105.npz $P2/v3_mpf_train_seed106.npz $P2/v3_mpr_train_seed107.npz $P2/r3_mpf_train_seed108.npz --members 5 --folds 0 --out ranker_r3_ens5.pt > ranker_r3_ens5.json
# Round 3 (adds r3_mpf_train_seed108), five members, all five seeds (a candidate for a later bundle; not shipped)
for t in multi-push-random multi-push-fixed; do for s in 0 1 2 3 4; do OMP_NUM_THREADS=1 python -m legmanip eval --task $t --method ours --episodes 40 --seed $s --rerank ranker_r3_ens5.pt --json --out evals/r3ens5_${t}_seed$s.json; done; done
python compare.py "evals/r3ens5_{task}_seed{seed}.json" 0,1,2,3,4 > r3ens5_vs_bundled.txt
# Round 4, started at the end of the session for the next one (saved after every episode; the .npz stays in the
# working tree, not committed): multi-push-random states the shipped ensemble visits
OMP_NUM_THREADS=1 python -m legmanip rerank collect --task multi-push-random --episodes 80 --seed 109 --ranker ../../../integration/src/legmanip/checkpoints/rankers/multi-push-random__ours.pt --out data/pkg/r4_mpr_train_seed109.npz --progress > data/r4_mpr_train_seed109.json
# (the round-4 collection was stopped after the episodes its .npz holds, to free a core for:)
# PyBullet, seeds 1 and 2: the same pair
for s in 1 2; do for t in multi-push-random multi-push-fixed; do OMP_NUM_THREADS=1 python -m legmanip eval --task $t --method ours --sim pybullet --episodes 40 --seed $s --json --out pybullet/bundled_${t}_seed$s.json; OMP_NUM_THREADS=1 python -m legmanip eval --task $t --method ours --sim pybullet --episodes 40 --seed $s --rerank bundled --json --out pybullet/rerank_${t}_seed$s.json; done; done
python pybullet/pair.py 0,1,2 > pybullet/pair_seeds012.txt
