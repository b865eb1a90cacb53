"""The learning algorithms as every table and figure names them: their
order (ORDER: rows, legends and the choices of --algo), their labels and
their colours. The deep-RL baselines (it2lab.drl) have labels and colours
too; they are not choices of the experiment's --algo."""

ORDER = ("it2fnn-q", "fnn-q", "fnn-q81", "bp-q", "stream-q")
LABEL = {"it2fnn-q": "IT2FNN-Q", "fnn-q": "FNN-Q", "fnn-q81": "FNN-Q81", "bp-q": "BP-Q",
         "stream-q": "StreamQ",
         "dqn-default": "DQN", "ppo-default": "PPO", "dqn-tuned": "DQN (tuned)",
         "ppo-tuned": "PPO (tuned)"}
COLOR = {"it2fnn-q": "tab:blue", "fnn-q": "tab:orange", "fnn-q81": "tab:purple",
         "bp-q": "tab:green", "stream-q": "tab:brown",
         "dqn-default": "tab:red", "ppo-default": "tab:olive", "dqn-tuned": "tab:pink",
         "ppo-tuned": "tab:gray"}


def rank(algo):
    """Sort key: ORDER's place, unknown names after, by name."""
    return (ORDER.index(algo), algo) if algo in ORDER else (len(ORDER), algo)


def label(algo):
    return LABEL.get(algo, algo)
