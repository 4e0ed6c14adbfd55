# How far the curriculum levels are from the target: 30 starts per level (eval seed 1000000), move bound of each start; greedy success of the line:25 seed-0 target_kl model. Run from the repository root.
mkdir -p /tmp/lv
M=runs/targetkl-25/line_25/cnn3-1-64-512-32/seed-0
for t in line:25 line:50; do
for p in 1 2 4 8 16 32 64 128 256 512 1024 2048 4096 0; do
  extra="--perturb $p"; [ $p = 0 ] && extra=""
  OMP_NUM_THREADS=1 nice -n 19 build/bin/cubeswarm eval --model $M --target $t $extra --episodes 30 --end-loops --planner-episodes 0 --out /tmp/lv/$t-$p.json > /dev/null 2>&1
done; done
# One-move starts with the full S_max: how many moves the seed-0 model takes (one-move-*.json).
for mode in greedy sample; do
  OMP_NUM_THREADS=1 build/bin/cubeswarm eval --model $M --perturb 1 --mode $mode --episodes 50 --planner-episodes 0 --out results/curriculum-level-distance/one-move-$mode.json > /dev/null
done
