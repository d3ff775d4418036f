"""A short Stable-Baselines3 PPO training on reachrl's environments (Panda reach, agent 3:
the policy's action is a residual on the DLS velocity), then its evaluation on the program's
fixed test episodes. Needs `pip install stable-baselines3`.

    python python/examples/train_sb3.py --steps 200000
"""

import argparse

import numpy as np
from stable_baselines3 import PPO

import reachrl
from reachrl.sb3 import Sb3VecEnv


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=200_000)
    ap.add_argument("--envs", type=int, default=100)
    ap.add_argument("--seed", type=int, default=0)
    a = ap.parse_args()
    env = Sb3VecEnv(a.envs, robot="panda", task="reach", agent=3)
    # The thesis's PPO settings (its Table 6.2; SB3's defaults otherwise).
    model = PPO("MlpPolicy", env, n_steps=1000, batch_size=2048, n_epochs=10, gamma=0.95,
                learning_rate=3e-4, policy_kwargs={"net_arch": [128, 128, 128]}, seed=a.seed,
                device="cpu", verbose=1)
    model.learn(total_timesteps=a.steps)
    # The fixed test episodes, deterministic actions, to the end of each episode.
    test = reachrl.VectorEnv(1000, robot="panda", task="reach", agent=3)
    starts, targets = test.test_episodes(1000)
    obs, _ = test.reset(options={"starts": starts, "targets": targets})
    while True:
        action, _ = model.predict(obs, deterministic=True)
        obs, _, term, trunc, info = test.step(action)
        if (term | trunc).all():
            d = info["final_distance"]
            break
    print(f"MAE {100 * d.mean():.2f} cm, SR@1cm {(d < 0.01).mean():.3f}, SR@5cm {(d < 0.05).mean():.3f}")


if __name__ == "__main__":
    main()
