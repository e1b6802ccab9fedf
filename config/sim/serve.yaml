# Episodes of the embedded simulator (`dafctl sim serve`, the sim_bridge
# component). Every key is optional; these are the defaults.
episodes: 10
seed: 1
shard: "0/1"                # play only the episodes k with k mod N == K ("K/N"; dafctl eval-nav --shard)
split: test                 # rooms of this split of each family (config/sim/<family>.yaml)
families: [kitchen, study]  # each episode picks one at random
camera:                     # the agent's head camera (pinhole, square pixels)
  width: 300                # the benchmark's 300 x 300
  height: 300
  fov_deg: 90               # horizontal
  mount_height: 1.2         # m above the floor at the start (the torso moves it)
  tilt_deg: 30              # below the horizon, so the floor near the agent is in view
  shading: textured         # or flat: each surface in its base colour, cheaper for training learning agents
render_threads: 2           # per view; the agent waits for it, so both cores render (same image for any count)
body:
  radius: 0.2               # m, for collisions
  step: 0.25                # m per move_forward
  turn_deg: 30              # per turn_left / turn_right
  torso:                    # the camera's height above the floor (m) as the torso slides
    min_height: 0.6
    max_height: 1.7
    up: 0.5                 # per torso_up (Find Fallen's step)
    down: 0.3               # per torso_down; a slide past an end is ignored and counted
max_steps: 200              # actions per episode, found claims included
max_found_claims: 2
min_target_pixels: 1        # of the target in the view for a claim to succeed
success_distance: 2.0       # m, agent base to target centre
reward:                     # Find Fallen's reward (tdw_gym.py; sim_bridge/include/daf/sim/find_fallen_reward.hpp)
  step_cost: 0.01           # paid on every action
  success: 10               # for a found claim that succeeds
  approach: 1               # times the sign of the distance's decrease, on an action that moved the agent
  min_move: 0.01            # m: a move shorter than this earns no approach term
step_timeout: 10            # s without an action for the current step: the episode fails
start_timeout: 60           # s for the first action of an episode (components load models)
wait_for_agent: 30          # s to wait for an agent before the first episode
start_delay: 0              # s more before it, for observers (recorders, viewers) to find every writer
repeat_period: 2            # s: while no action answers a step, its pose and frame go out again (0: never)
labels: true                # publish the category and instance label images
records: ""                 # append one JSON line per episode to this file ("" = none)
publish_truth: false        # publish the true target on "truth" (only for the oracle bound)
