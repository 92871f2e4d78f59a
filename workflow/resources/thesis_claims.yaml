# The thesis's comparative claims of Chapter 4 ("Results"), one entry per testable comparison,
# in the order the thesis makes them. How to read the fields is in workflow/schemas/claims.schema.yaml.
#
# Conventions of this file:
# - A sentence that names no point in training is read over the later epochs (epochs: last_k);
#   `final` where it names the end ("after 100 epochs", "at the 100 epoch mark", "final",
#   "asymptotic"); early learning ("initial learning speed", "fastest learning behavior") is
#   epochs 1-20 of 100 and 1-70 of the normalization study's 350, unless the sentence names a number.
# - Where a sentence speaks of "performance" or "returns" without naming J or R, the claim is on
#   J (discounted_return), the metric the thesis reads first; a sentence naming both gives two claims.
# - A clause that only restates comparisons already encoded (same algorithms, environment, metric and
#   epochs) gets no claim of its own; claims on groups may still share single pairs.
# - DDPG and TD3 have no entropy: entropy claims name their `versus` among A2C, TRPO, PPO1, PPO2, SAC.
# - Claims of equality ("very similar", "roughly on par") and statements without a direction
#   between arms or algorithms are left out.
claims:

  # Section 4.1.1
  - id: hopper-gym-sac-best-j
    section: "4.1.1"
    figure: "4.1"
    quote: >-
      we can clearly see that SAC is the best performing algorithm in terms of the *discounted cumulative reward*  $J$  (see Figure 4.1)
    study: general
    environment: gym/hopper
    metric: discounted_return
    epochs: final
    claim: best
    algorithm: sac
  - id: hopper-gym-sac-best-j-early
    section: "4.1.1"
    figure: "4.1"
    quote: >-
      It not only has the fastest learning behavior, but also the highest peak performance at the later epochs.
    study: general
    environment: gym/hopper
    metric: discounted_return
    epochs: {from: 1, to: 20}
    claim: best
    algorithm: sac
    note: >-
      'fastest learning behavior' read as the highest mean J over epochs 1-20.
  - id: hopper-gym-sac-best-j-late
    section: "4.1.1"
    figure: "4.1"
    quote: >-
      It not only has the fastest learning behavior, but also the highest peak performance at the later epochs.
    study: general
    environment: gym/hopper
    metric: discounted_return
    epochs: last_k
    claim: best
    algorithm: sac
  - id: hopper-gym-ppo2-worse-j-early
    section: "4.1.1"
    figure: "4.1"
    quote: >-
      but those algorithms reach a lower peak performance and also converge a bit slower (especially PPO2)
    study: general
    environment: gym/hopper
    metric: discounted_return
    epochs: {from: 1, to: 20}
    claim: worse
    algorithm: ppo2
    versus: [trpo, ppo1]
    note: >-
      'those algorithms' are TRPO, PPO1 and PPO2, slower than SAC (encoded by hopper-gym-sac-best-j-early); 'especially PPO2' read as PPO2 learning slower than TRPO and PPO1, i.e. a lower mean J over epochs 1-20.
  - id: hopper-gym-a2c-worse-j
    section: "4.1.1"
    figure: "4.1"
    quote: >-
      In addition to that, those two algorithms also perform considerably worse in terms of average  $J$ .
    study: general
    environment: gym/hopper
    metric: discounted_return
    epochs: last_k
    claim: worse
    algorithm: a2c
    versus: [trpo, ppo1, ppo2, td3, sac]
    note: >-
      'those two algorithms' are A2C and DDPG; read as worse than each of the other five.
  - id: hopper-gym-ddpg-worse-j
    section: "4.1.1"
    figure: "4.1"
    quote: >-
      In addition to that, those two algorithms also perform considerably worse in terms of average  $J$ .
    study: general
    environment: gym/hopper
    metric: discounted_return
    epochs: last_k
    claim: worse
    algorithm: ddpg
    versus: [trpo, ppo1, ppo2, td3, sac]
    note: >-
      'those two algorithms' are A2C and DDPG; read as worse than each of the other five.
  - id: hopper-pybullet-sac-best-j
    section: "4.1.1"
    figure: "4.1"
    quote: >-
      look similar in terms of overall algorithm rankings when looking at  $J$  with SAC again performing the best
    study: general
    environment: pybullet/hopper
    metric: discounted_return
    epochs: last_k
    claim: best
    algorithm: sac
  - id: hopper-pybullet-td3-better-j
    section: "4.1.1"
    figure: "4.1"
    quote: >-
      TD3 scores a bit better on the PyBullet variant of Hopper reaching values nearly as good as SAC and outperforming the on-policy algorithms TRPO, PPO1 and PPO2 by a decent margin.
    study: general
    environment: pybullet/hopper
    metric: discounted_return
    epochs: last_k
    claim: better
    algorithm: td3
    versus: [trpo, ppo1, ppo2]
  - id: hopper-pybullet-trpo-worse-j-final
    section: "4.1.1"
    figure: "4.1"
    quote: >-
      Especially TRPO achieves results that are considerably worse comparatively reaching only 81% of the final SAC performance (cf. 91% on Gym Hopper).
    study: general
    environment: pybullet/hopper
    metric: discounted_return
    epochs: final
    claim: worse
    algorithm: trpo
    versus: [td3, sac]
    note: >-
      'considerably worse comparatively' read against the two leaders of the preceding sentences, TD3 and SAC; TRPO against PPO2 is hopper-pybullet-ppo2-better-j.
  - id: hopper-dmc-sac-best-j
    section: "4.1.1"
    figure: "4.1"
    quote: >-
      SAC is the only algorithm that shows a noticeable performance increase, but still can not reach very high  $J$  values.
    study: general
    environment: dmc/hopper
    metric: discounted_return
    epochs: last_k
    claim: best
    algorithm: sac
  - id: hopper-gym-td3-best-r
    section: "4.1.1"
    figure: "4.2"
    quote: >-
      On Gym Hopper, TD3 appears to be the best performing algorithm.
    study: general
    environment: gym/hopper
    metric: return
    epochs: last_k
    claim: best
    algorithm: td3
  - id: hopper-gym-sac-best-r-early
    section: "4.1.1"
    figure: "4.2"
    quote: >-
      SAC shows a very fast initial learning behavior (as is the case when looking at the  $J$  curve)
    study: general
    environment: gym/hopper
    metric: return
    epochs: {from: 1, to: 20}
    claim: best
    algorithm: sac
    note: >-
      read as on J (where SAC has 'the fastest learning behavior'): the highest mean R over epochs 1-20.
  - id: hopper-gym-sac-worse-r-final
    section: "4.1.1"
    figure: "4.2"
    quote: >-
      but then seemingly drops in performance and ends up with the third worst final undiscounted return at the 100 epoch mark
    study: general
    environment: gym/hopper
    metric: return
    epochs: final
    claim: worse
    algorithm: sac
    versus: [trpo, ppo1, ppo2, td3]
    note: >-
      'third worst' of seven: below four algorithms; the two below it are A2C and DDPG, which the thesis calls the worst on R (hopper-gym-a2c-worse-r, hopper-gym-ddpg-worse-r).
  - id: hopper-gym-sac-better-r-final
    section: "4.1.1"
    figure: "4.2"
    quote: >-
      but then seemingly drops in performance and ends up with the third worst final undiscounted return at the 100 epoch mark
    study: general
    environment: gym/hopper
    metric: return
    epochs: final
    claim: better
    algorithm: sac
    versus: [a2c, ddpg]
    note: >-
      'third worst' of seven: above exactly two, read as A2C and DDPG (the worst on R per the thesis).
  - id: hopper-gym-sac-worse-length-final
    section: "4.1.1"
    figure: "4.3"
    quote: >-
      SAC, however, in this case, learns a policy that focuses on maximizing the immediate (short-term) reward at each timestep (e.g. by trying to reach a very high forward velocity), which leads to shorter episodes, because out-of-bounds states are reached faster, and, consequently, less undiscounted cumulative reward.
    study: general
    environment: gym/hopper
    metric: length
    epochs: final
    claim: worse
    algorithm: sac
    versus: [trpo, ppo1, ppo2, td3]
    note: >-
      explains why SAC 'ends up with the third worst final undiscounted return at the 100 epoch mark' on Gym Hopper, with the episode lengths of Figure 4.3: read as SAC's mean episode length at the final epoch below those of the four algorithms above it on R there (hopper-gym-sac-worse-r-final). Shorter than A2C and DDPG is not implied (SAC is above them on R), so they are not in versus.
  - id: hopper-pybullet-sac-best-r
    section: "4.1.1"
    figure: "4.2"
    quote: >-
      This discrepancy can not be observed for SAC on the PyBullet Hopper environment where the algorithm leads in performance for both  $J$  and  $R$
    study: general
    environment: pybullet/hopper
    metric: return
    epochs: last_k
    claim: best
    algorithm: sac
  - id: hopper-dmc-sac-best-r
    section: "4.1.1"
    figure: "4.2"
    quote: >-
      Apart from SAC, no algorithm can achieve notable return values as it is the case for  $J$ 
    study: general
    environment: dmc/hopper
    metric: return
    epochs: last_k
    claim: best
    algorithm: sac
  - id: hopper-gym-ppo2-worse-r
    section: "4.1.1"
    figure: "4.2"
    quote: >-
      On the Gym Hopper environment, the PPO2 performance appears worse than the performance of PPO1 and TRPO although it is roughly on par in terms of  $J$ .
    study: general
    environment: gym/hopper
    metric: return
    epochs: last_k
    claim: worse
    algorithm: ppo2
    versus: [ppo1, trpo]
  - id: hopper-pybullet-trpo-better-r
    section: "4.1.1"
    figure: "4.2"
    quote: >-
      The same phenomenon can be observed for PPO2 on PyBullet Hopper with TRPO reaching better  $R$  values, but PPO2 achieving better values for  $J$ .
    study: general
    environment: pybullet/hopper
    metric: return
    epochs: last_k
    claim: better
    algorithm: trpo
    versus: [ppo2]
  - id: hopper-pybullet-ppo2-better-j
    section: "4.1.1"
    figure: "4.1"
    quote: >-
      The same phenomenon can be observed for PPO2 on PyBullet Hopper with TRPO reaching better  $R$  values, but PPO2 achieving better values for  $J$ .
    study: general
    environment: pybullet/hopper
    metric: discounted_return
    epochs: last_k
    claim: better
    algorithm: ppo2
    versus: [trpo]
    note: >-
      the sentence stands in the paragraph on R (Figure 4.2); its J half reads off Figure 4.1.
  - id: hopper-gym-a2c-worse-r
    section: "4.1.1"
    figure: "4.2"
    quote: >-
      A2C and DDPG still have the worst performances also when looking at  $R$ , but they appear a bit closer on the PyBullet variant.
    study: general
    environment: gym/hopper
    metric: return
    epochs: last_k
    claim: worse
    algorithm: a2c
    versus: [trpo, ppo1, ppo2, td3, sac]
    note: >-
      read for Gym and PyBullet Hopper (the sentence contrasts the two); 'the worst' of the pair: each worse than the other five.
  - id: hopper-gym-ddpg-worse-r
    section: "4.1.1"
    figure: "4.2"
    quote: >-
      A2C and DDPG still have the worst performances also when looking at  $R$ , but they appear a bit closer on the PyBullet variant.
    study: general
    environment: gym/hopper
    metric: return
    epochs: last_k
    claim: worse
    algorithm: ddpg
    versus: [trpo, ppo1, ppo2, td3, sac]
    note: >-
      read for Gym and PyBullet Hopper (the sentence contrasts the two); 'the worst' of the pair: each worse than the other five.
  - id: hopper-pybullet-a2c-worse-r
    section: "4.1.1"
    figure: "4.2"
    quote: >-
      A2C and DDPG still have the worst performances also when looking at  $R$ , but they appear a bit closer on the PyBullet variant.
    study: general
    environment: pybullet/hopper
    metric: return
    epochs: last_k
    claim: worse
    algorithm: a2c
    versus: [trpo, ppo1, ppo2, td3, sac]
    note: >-
      read for Gym and PyBullet Hopper (the sentence contrasts the two); 'the worst' of the pair: each worse than the other five.
  - id: hopper-pybullet-ddpg-worse-r
    section: "4.1.1"
    figure: "4.2"
    quote: >-
      A2C and DDPG still have the worst performances also when looking at  $R$ , but they appear a bit closer on the PyBullet variant.
    study: general
    environment: pybullet/hopper
    metric: return
    epochs: last_k
    claim: worse
    algorithm: ddpg
    versus: [trpo, ppo1, ppo2, td3, sac]
    note: >-
      read for Gym and PyBullet Hopper (the sentence contrasts the two); 'the worst' of the pair: each worse than the other five.
  - id: hopper-gym-ddpg-overestimates-v
    section: "4.1.1"
    figure: "4.4"
    quote: >-
      The before mentioned instability of DDPG is also clearly depicted by its exploding value function estimates which can be seen in Figure 4.4.
    study: general
    environment: gym/hopper
    metric: value_estimate
    epochs: last_k
    claim: overestimates
    algorithm: ddpg
    note: >-
      'exploding value function estimates' read as V far above J; the sentence names no library, Chapter 5 places it on 'Gym and PyBullet Hopper in Figure 4.4' and calls it overestimation.
  - id: hopper-pybullet-ddpg-overestimates-v
    section: "4.1.1"
    figure: "4.4"
    quote: >-
      The before mentioned instability of DDPG is also clearly depicted by its exploding value function estimates which can be seen in Figure 4.4.
    study: general
    environment: pybullet/hopper
    metric: value_estimate
    epochs: last_k
    claim: overestimates
    algorithm: ddpg
    note: >-
      'exploding value function estimates' read as V far above J; the sentence names no library, Chapter 5 places it on 'Gym and PyBullet Hopper in Figure 4.4' and calls it overestimation.
  - id: hopper-pybullet-sac-underestimates-v
    section: "4.1.1"
    figure: "4.4"
    quote: >-
      Notably, SAC and TD3 seem to underestimate the value of the starting states on the PyBullet Hopper environment, because of their Double Q-Learning method.
    study: general
    environment: pybullet/hopper
    metric: value_estimate
    epochs: last_k
    claim: underestimates
    algorithm: sac
  - id: hopper-pybullet-td3-underestimates-v
    section: "4.1.1"
    figure: "4.4"
    quote: >-
      Notably, SAC and TD3 seem to underestimate the value of the starting states on the PyBullet Hopper environment, because of their Double Q-Learning method.
    study: general
    environment: pybullet/hopper
    metric: value_estimate
    epochs: last_k
    claim: underestimates
    algorithm: td3
  - id: hopper-gym-sac-worse-entropy-early
    section: "4.1.1"
    figure: "4.5"
    quote: >-
      The entropy of SAC lowers much faster than it does for the other algorithms on both the Gym and the PyBullet variants of Hopper and subsequently stays on roughly the same value.
    study: general
    environment: gym/hopper
    metric: entropy
    epochs: {from: 1, to: 10}
    claim: worse
    algorithm: sac
    versus: [a2c, trpo, ppo1, ppo2]
    note: >-
      'lowers much faster' read as a lower mean entropy over the first 10 epochs; 'the other algorithms' are those with an entropy (DDPG and TD3 have none).
  - id: hopper-pybullet-sac-worse-entropy-early
    section: "4.1.1"
    figure: "4.5"
    quote: >-
      The entropy of SAC lowers much faster than it does for the other algorithms on both the Gym and the PyBullet variants of Hopper and subsequently stays on roughly the same value.
    study: general
    environment: pybullet/hopper
    metric: entropy
    epochs: {from: 1, to: 10}
    claim: worse
    algorithm: sac
    versus: [a2c, trpo, ppo1, ppo2]
    note: >-
      'lowers much faster' read as a lower mean entropy over the first 10 epochs; 'the other algorithms' are those with an entropy (DDPG and TD3 have none).
  - id: hopper-dmc-ppo1-worse-entropy-vs-sac
    section: "4.1.1"
    figure: "4.5"
    quote: >-
      In contrast to that, PPO1 and especially PPO2 lower their entropy values much further though initially not as fast.
    study: general
    environment: dmc/hopper
    metric: entropy
    epochs: last_k
    claim: worse
    algorithm: ppo1
    versus: [sac]
    note: >-
      'further' than SAC on DeepMind Hopper, which 'only slightly decreases its entropy at the start and stays there'.
  - id: hopper-dmc-ppo2-worse-entropy-vs-sac
    section: "4.1.1"
    figure: "4.5"
    quote: >-
      In contrast to that, PPO1 and especially PPO2 lower their entropy values much further though initially not as fast.
    study: general
    environment: dmc/hopper
    metric: entropy
    epochs: last_k
    claim: worse
    algorithm: ppo2
    versus: [sac]
    note: >-
      'further' than SAC on DeepMind Hopper, which 'only slightly decreases its entropy at the start and stays there'.
  - id: hopper-dmc-ppo2-worse-entropy-vs-ppo1
    section: "4.1.1"
    figure: "4.5"
    quote: >-
      In contrast to that, PPO1 and especially PPO2 lower their entropy values much further though initially not as fast.
    study: general
    environment: dmc/hopper
    metric: entropy
    epochs: last_k
    claim: worse
    algorithm: ppo2
    versus: [ppo1]
    note: >-
      'especially PPO2' read as PPO2 ending with a lower entropy than PPO1.
  - id: hopper-dmc-a2c-better-entropy
    section: "4.1.1"
    figure: "4.5"
    quote: >-
      For A2C and TRPO, nearly no decrease in the entropy values is visible, which can be explained by the fact that no performance gains are made and the agents want to keep exploring.
    study: general
    environment: dmc/hopper
    metric: entropy
    epochs: last_k
    claim: better
    algorithm: a2c
    versus: [ppo1, ppo2]
    note: >-
      on DeepMind Hopper (the paragraph's subject); 'nearly no decrease' read against PPO1 and PPO2, which 'lower their entropy values much further': a higher entropy than theirs at the later epochs.
  - id: hopper-dmc-trpo-better-entropy
    section: "4.1.1"
    figure: "4.5"
    quote: >-
      For A2C and TRPO, nearly no decrease in the entropy values is visible, which can be explained by the fact that no performance gains are made and the agents want to keep exploring.
    study: general
    environment: dmc/hopper
    metric: entropy
    epochs: last_k
    claim: better
    algorithm: trpo
    versus: [ppo1, ppo2]
    note: >-
      on DeepMind Hopper (the paragraph's subject); 'nearly no decrease' read against PPO1 and PPO2, which 'lower their entropy values much further': a higher entropy than theirs at the later epochs.

  # Section 4.1.2
  - id: walker-gym-sac-best-j
    section: "4.1.2"
    figure: "4.6"
    quote: >-
      SAC achieves the best performance regarding the *discounted cumulative reward*  $J$  (see Figure 4.6) closely followed by the results of TD3
    study: general
    environment: gym/walker
    metric: discounted_return
    epochs: last_k
    claim: best
    algorithm: sac
  - id: walker-pybullet-sac-best-j
    section: "4.1.2"
    figure: "4.6"
    quote: >-
      SAC achieves the best performance regarding the *discounted cumulative reward*  $J$  (see Figure 4.6) closely followed by the results of TD3
    study: general
    environment: pybullet/walker
    metric: discounted_return
    epochs: last_k
    claim: best
    algorithm: sac
  - id: walker-gym-td3-better-j
    section: "4.1.2"
    figure: "4.6"
    quote: >-
      SAC achieves the best performance regarding the *discounted cumulative reward*  $J$  (see Figure 4.6) closely followed by the results of TD3
    study: general
    environment: gym/walker
    metric: discounted_return
    epochs: last_k
    claim: better
    algorithm: td3
    versus: [a2c, trpo, ppo1, ppo2, ddpg]
    note: >-
      'closely followed by the results of TD3' read as TD3 second: above the five others.
  - id: walker-pybullet-td3-better-j
    section: "4.1.2"
    figure: "4.6"
    quote: >-
      SAC achieves the best performance regarding the *discounted cumulative reward*  $J$  (see Figure 4.6) closely followed by the results of TD3
    study: general
    environment: pybullet/walker
    metric: discounted_return
    epochs: last_k
    claim: better
    algorithm: td3
    versus: [a2c, trpo, ppo1, ppo2, ddpg]
    note: >-
      'closely followed by the results of TD3' read as TD3 second: above the five others.
  - id: walker-pybullet-sac-better-j-early
    section: "4.1.2"
    figure: "4.6"
    quote: >-
      On PyBullet Walker, those two algorithms also have a much faster initial learning behavior compared to the other algorithms breaking the mark of  $J = 100$  convincingly after only 10 epochs
    study: general
    environment: pybullet/walker
    metric: discounted_return
    epochs: {from: 1, to: 10}
    claim: better
    algorithm: sac
    versus: [a2c, trpo, ppo1, ppo2, ddpg]
  - id: walker-pybullet-td3-better-j-early
    section: "4.1.2"
    figure: "4.6"
    quote: >-
      On PyBullet Walker, those two algorithms also have a much faster initial learning behavior compared to the other algorithms breaking the mark of  $J = 100$  convincingly after only 10 epochs
    study: general
    environment: pybullet/walker
    metric: discounted_return
    epochs: {from: 1, to: 10}
    claim: better
    algorithm: td3
    versus: [a2c, trpo, ppo1, ppo2, ddpg]
  - id: walker-dmc-sac-better-j-early
    section: "4.1.2"
    figure: "4.6"
    quote: >-
      The same can be said for the DeepMind version of Walker where SAC and TD3 significantly outperform the other algorithms both in terms of initial learning speed and also in terms of asymptotic performance.
    study: general
    environment: dmc/walker
    metric: discounted_return
    epochs: {from: 1, to: 20}
    claim: better
    algorithm: sac
    versus: [a2c, trpo, ppo1, ppo2, ddpg]
  - id: walker-dmc-td3-better-j-early
    section: "4.1.2"
    figure: "4.6"
    quote: >-
      The same can be said for the DeepMind version of Walker where SAC and TD3 significantly outperform the other algorithms both in terms of initial learning speed and also in terms of asymptotic performance.
    study: general
    environment: dmc/walker
    metric: discounted_return
    epochs: {from: 1, to: 20}
    claim: better
    algorithm: td3
    versus: [a2c, trpo, ppo1, ppo2, ddpg]
  - id: walker-dmc-sac-better-j-final
    section: "4.1.2"
    figure: "4.6"
    quote: >-
      The same can be said for the DeepMind version of Walker where SAC and TD3 significantly outperform the other algorithms both in terms of initial learning speed and also in terms of asymptotic performance.
    study: general
    environment: dmc/walker
    metric: discounted_return
    epochs: final
    claim: better
    algorithm: sac
    versus: [a2c, trpo, ppo1, ppo2, ddpg]
  - id: walker-dmc-td3-better-j-final
    section: "4.1.2"
    figure: "4.6"
    quote: >-
      The same can be said for the DeepMind version of Walker where SAC and TD3 significantly outperform the other algorithms both in terms of initial learning speed and also in terms of asymptotic performance.
    study: general
    environment: dmc/walker
    metric: discounted_return
    epochs: final
    claim: better
    algorithm: td3
    versus: [a2c, trpo, ppo1, ppo2, ddpg]
  - id: walker-pybullet-ppo1-worse-j-late
    section: "4.1.2"
    figure: "4.6"
    quote: >-
      especially on PyBullet where all three algorithms show nearly the exact same learning behavior only differing in a small drop in performance of PPO1 at the later epochs
    study: general
    environment: pybullet/walker
    metric: discounted_return
    epochs: last_k
    claim: worse
    algorithm: ppo1
    versus: [trpo, ppo2]
    note: >-
      the 'small drop' read as PPO1 below TRPO and PPO2 at the later epochs.
  - id: walker-gym-ppo1-better-j-early
    section: "4.1.2"
    figure: "4.6"
    quote: >-
      On Gym Walker, PPO1 starts off with a bit faster initial learning speed, but ends up at roughly the same final values as PPO2 and TRPO at the 100 epoch mark.
    study: general
    environment: gym/walker
    metric: discounted_return
    epochs: {from: 1, to: 20}
    claim: better
    algorithm: ppo1
    versus: [ppo2, trpo]
  - id: walker-dmc-ppo1-better-j
    section: "4.1.2"
    figure: "4.6"
    quote: >-
      For DeepMind Walker, PPO1 seems to outperform TRPO and PPO2 significantly, but still does not come close to the performance of SAC and TD3.
    study: general
    environment: dmc/walker
    metric: discounted_return
    epochs: last_k
    claim: better
    algorithm: ppo1
    versus: [trpo, ppo2]
  - id: walker-gym-ddpg-worst-j
    section: "4.1.2"
    figure: "4.6"
    quote: >-
      While it is the worst performing algorithm on Gym Walker reaching only less than half the amount of discounted cumulative reward that TRPO, PPO1 and PPO2 achieved
    study: general
    environment: gym/walker
    metric: discounted_return
    epochs: last_k
    claim: worst
    algorithm: ddpg
  - id: walker-dmc-ddpg-better-j-late
    section: "4.1.2"
    figure: "4.6"
    quote: >-
      The difference is even bigger for the DeepMind variant of Walker where DDPG even manages to outperform TRPO and PPO2 at the later epochs.
    study: general
    environment: dmc/walker
    metric: discounted_return
    epochs: last_k
    claim: better
    algorithm: ddpg
    versus: [trpo, ppo2]
  - id: walker-dmc-ddpg-worse-j-early
    section: "4.1.2"
    figure: "4.6"
    quote: >-
      The initial learning progress is slightly slower though and the variance of the results is significantly higher as well.
    study: general
    environment: dmc/walker
    metric: discounted_return
    epochs: {from: 1, to: 20}
    claim: worse
    algorithm: ddpg
    versus: [trpo, ppo2]
    note: >-
      follows the sentence on DDPG outperforming TRPO and PPO2 on DeepMind Walker; 'slower' read as a lower mean J than theirs over epochs 1-20.
  - id: walker-dmc-td3-worse-r
    section: "4.1.2"
    figure: "4.7"
    quote: >-
      TD3 manages to reach results that are just as good as the ones of SAC on the Gym and PyBullet variant, but still lacks behind for DeepMind Walker.
    study: general
    environment: dmc/walker
    metric: return
    epochs: last_k
    claim: worse
    algorithm: td3
    versus: [sac]
  - id: walker-pybullet-ppo2-worse-r
    section: "4.1.2"
    figure: "4.7"
    quote: >-
      with the exception of PPO2 that is achieving slightly worse results for  $R$  on PyBullet compared to TRPO and PPO1, which is not the case when looking at  $J$ 
    study: general
    environment: pybullet/walker
    metric: return
    epochs: last_k
    claim: worse
    algorithm: ppo2
    versus: [trpo, ppo1]
  - id: walker-gym-ddpg-worst-r
    section: "4.1.2"
    figure: "4.7"
    quote: >-
      It seems to have nearly no improvement for this evaluation criterion making it clearly the worst performing algorithm on this specific environment implementation.
    study: general
    environment: gym/walker
    metric: return
    epochs: last_k
    claim: worst
    algorithm: ddpg
    note: >-
      the preceding sentence says 'For Gym Hopper', but it stands in the Walker section on Figure 4.7 and Chapter 5 cites it as 'no learning at all (e.g. Gym Walker, see Fig. 4.7)': read as Gym Walker.
  - id: walker-gym-ddpg-worse-length
    section: "4.1.2"
    figure: "4.8"
    quote: >-
      While SAC and TD3 manage to consistently reach nearly the maximum amount of timesteps per episode after 100 epochs, DDPG does not even find a policy that regularly leads to the robot walking for more than 200 timesteps per episode before falling over.
    study: general
    environment: gym/walker
    metric: length
    epochs: final
    claim: worse
    algorithm: ddpg
    versus: [sac, td3]
  - id: walker-gym-sac-underestimates-v
    section: "4.1.2"
    figure: "4.9"
    quote: >-
      SAC and TD3 tend to underestimate the value of the initial states by a considerable margin for all libraries, especially at the later stages of the learning process.
    study: general
    environment: gym/walker
    metric: value_estimate
    epochs: last_k
    claim: underestimates
    algorithm: sac
  - id: walker-gym-td3-underestimates-v
    section: "4.1.2"
    figure: "4.9"
    quote: >-
      SAC and TD3 tend to underestimate the value of the initial states by a considerable margin for all libraries, especially at the later stages of the learning process.
    study: general
    environment: gym/walker
    metric: value_estimate
    epochs: last_k
    claim: underestimates
    algorithm: td3
  - id: walker-pybullet-sac-underestimates-v
    section: "4.1.2"
    figure: "4.9"
    quote: >-
      SAC and TD3 tend to underestimate the value of the initial states by a considerable margin for all libraries, especially at the later stages of the learning process.
    study: general
    environment: pybullet/walker
    metric: value_estimate
    epochs: last_k
    claim: underestimates
    algorithm: sac
  - id: walker-pybullet-td3-underestimates-v
    section: "4.1.2"
    figure: "4.9"
    quote: >-
      SAC and TD3 tend to underestimate the value of the initial states by a considerable margin for all libraries, especially at the later stages of the learning process.
    study: general
    environment: pybullet/walker
    metric: value_estimate
    epochs: last_k
    claim: underestimates
    algorithm: td3
  - id: walker-dmc-sac-underestimates-v
    section: "4.1.2"
    figure: "4.9"
    quote: >-
      SAC and TD3 tend to underestimate the value of the initial states by a considerable margin for all libraries, especially at the later stages of the learning process.
    study: general
    environment: dmc/walker
    metric: value_estimate
    epochs: last_k
    claim: underestimates
    algorithm: sac
  - id: walker-dmc-td3-underestimates-v
    section: "4.1.2"
    figure: "4.9"
    quote: >-
      SAC and TD3 tend to underestimate the value of the initial states by a considerable margin for all libraries, especially at the later stages of the learning process.
    study: general
    environment: dmc/walker
    metric: value_estimate
    epochs: last_k
    claim: underestimates
    algorithm: td3
  - id: walker-gym-ddpg-overestimates-v
    section: "4.1.2"
    figure: "4.9"
    quote: >-
      In contrast to that, DDPG tends to overestimate this value by nearly 100% of the actual observed  $J$  values for the Gym and PyBullet implementations.
    study: general
    environment: gym/walker
    metric: value_estimate
    epochs: last_k
    claim: overestimates
    algorithm: ddpg
  - id: walker-pybullet-ddpg-overestimates-v
    section: "4.1.2"
    figure: "4.9"
    quote: >-
      In contrast to that, DDPG tends to overestimate this value by nearly 100% of the actual observed  $J$  values for the Gym and PyBullet implementations.
    study: general
    environment: pybullet/walker
    metric: value_estimate
    epochs: last_k
    claim: overestimates
    algorithm: ddpg

  # Section 4.1.3
  - id: cheetah-gym-a2c-worst-j
    section: "4.1.3"
    figure: "4.11"
    quote: >-
      A2C always achieves the worst result overall, which mirrors what can be observed for the other benchmark tasks.
    study: general
    environment: gym/cheetah
    metric: discounted_return
    epochs: last_k
    claim: worst
    algorithm: a2c
  - id: cheetah-pybullet-a2c-worst-j
    section: "4.1.3"
    figure: "4.11"
    quote: >-
      A2C always achieves the worst result overall, which mirrors what can be observed for the other benchmark tasks.
    study: general
    environment: pybullet/cheetah
    metric: discounted_return
    epochs: last_k
    claim: worst
    algorithm: a2c
  - id: cheetah-dmc-a2c-worst-j
    section: "4.1.3"
    figure: "4.11"
    quote: >-
      A2C always achieves the worst result overall, which mirrors what can be observed for the other benchmark tasks.
    study: general
    environment: dmc/cheetah
    metric: discounted_return
    epochs: last_k
    claim: worst
    algorithm: a2c
  - id: cheetah-pybullet-trpo-worse-j
    section: "4.1.3"
    figure: "4.11"
    quote: >-
      TRPO lacks a bit behind though.
    study: general
    environment: pybullet/cheetah
    metric: discounted_return
    epochs: last_k
    claim: worse
    algorithm: trpo
    versus: [ppo1, ppo2, ddpg, td3, sac]
    note: >-
      follows 'For PyBullet Cheetah, PPO1 and PPO2 even manage to achieve similar J values as the top performing algorithms for this library (SAC, DDPG and TD3)': read as TRPO below those five.
  - id: cheetah-gym-td3-better-j-early
    section: "4.1.3"
    figure: "4.11"
    quote: >-
      Not only do they have the best sample efficiency with a fast initial learning speed, but also do they reach by far the best final performances after 100 epochs for those environments.
    study: general
    environment: gym/cheetah
    metric: discounted_return
    epochs: {from: 1, to: 20}
    claim: better
    algorithm: td3
    versus: [a2c, trpo, ppo1, ppo2, ddpg]
    note: >-
      'they' are TD3 and SAC on Gym and DeepMind Cheetah; each above the five others.
  - id: cheetah-gym-sac-better-j-early
    section: "4.1.3"
    figure: "4.11"
    quote: >-
      Not only do they have the best sample efficiency with a fast initial learning speed, but also do they reach by far the best final performances after 100 epochs for those environments.
    study: general
    environment: gym/cheetah
    metric: discounted_return
    epochs: {from: 1, to: 20}
    claim: better
    algorithm: sac
    versus: [a2c, trpo, ppo1, ppo2, ddpg]
    note: >-
      'they' are TD3 and SAC on Gym and DeepMind Cheetah; each above the five others.
  - id: cheetah-dmc-td3-better-j-early
    section: "4.1.3"
    figure: "4.11"
    quote: >-
      Not only do they have the best sample efficiency with a fast initial learning speed, but also do they reach by far the best final performances after 100 epochs for those environments.
    study: general
    environment: dmc/cheetah
    metric: discounted_return
    epochs: {from: 1, to: 20}
    claim: better
    algorithm: td3
    versus: [a2c, trpo, ppo1, ppo2, ddpg]
    note: >-
      'they' are TD3 and SAC on Gym and DeepMind Cheetah; each above the five others.
  - id: cheetah-dmc-sac-better-j-early
    section: "4.1.3"
    figure: "4.11"
    quote: >-
      Not only do they have the best sample efficiency with a fast initial learning speed, but also do they reach by far the best final performances after 100 epochs for those environments.
    study: general
    environment: dmc/cheetah
    metric: discounted_return
    epochs: {from: 1, to: 20}
    claim: better
    algorithm: sac
    versus: [a2c, trpo, ppo1, ppo2, ddpg]
    note: >-
      'they' are TD3 and SAC on Gym and DeepMind Cheetah; each above the five others.
  - id: cheetah-gym-td3-better-j-final
    section: "4.1.3"
    figure: "4.11"
    quote: >-
      Not only do they have the best sample efficiency with a fast initial learning speed, but also do they reach by far the best final performances after 100 epochs for those environments.
    study: general
    environment: gym/cheetah
    metric: discounted_return
    epochs: final
    claim: better
    algorithm: td3
    versus: [a2c, trpo, ppo1, ppo2, ddpg]
    note: >-
      'they' are TD3 and SAC on Gym and DeepMind Cheetah; each above the five others.
  - id: cheetah-gym-sac-better-j-final
    section: "4.1.3"
    figure: "4.11"
    quote: >-
      Not only do they have the best sample efficiency with a fast initial learning speed, but also do they reach by far the best final performances after 100 epochs for those environments.
    study: general
    environment: gym/cheetah
    metric: discounted_return
    epochs: final
    claim: better
    algorithm: sac
    versus: [a2c, trpo, ppo1, ppo2, ddpg]
    note: >-
      'they' are TD3 and SAC on Gym and DeepMind Cheetah; each above the five others.
  - id: cheetah-dmc-td3-better-j-final
    section: "4.1.3"
    figure: "4.11"
    quote: >-
      Not only do they have the best sample efficiency with a fast initial learning speed, but also do they reach by far the best final performances after 100 epochs for those environments.
    study: general
    environment: dmc/cheetah
    metric: discounted_return
    epochs: final
    claim: better
    algorithm: td3
    versus: [a2c, trpo, ppo1, ppo2, ddpg]
    note: >-
      'they' are TD3 and SAC on Gym and DeepMind Cheetah; each above the five others.
  - id: cheetah-dmc-sac-better-j-final
    section: "4.1.3"
    figure: "4.11"
    quote: >-
      Not only do they have the best sample efficiency with a fast initial learning speed, but also do they reach by far the best final performances after 100 epochs for those environments.
    study: general
    environment: dmc/cheetah
    metric: discounted_return
    epochs: final
    claim: better
    algorithm: sac
    versus: [a2c, trpo, ppo1, ppo2, ddpg]
    note: >-
      'they' are TD3 and SAC on Gym and DeepMind Cheetah; each above the five others.
  - id: cheetah-dmc-ddpg-worse-j
    section: "4.1.3"
    figure: "4.11"
    quote: >-
      On DeepMind Cheetah, it performs worse than every other algorithm except A2C.
    study: general
    environment: dmc/cheetah
    metric: discounted_return
    epochs: last_k
    claim: worse
    algorithm: ddpg
    versus: [trpo, ppo1, ppo2, td3, sac]
  - id: cheetah-gym-ddpg-better-j
    section: "4.1.3"
    figure: "4.11"
    quote: >-
      For Gym Cheetah, DDPG has the third best performance, but is far from reaching the values of SAC and TD3.
    study: general
    environment: gym/cheetah
    metric: discounted_return
    epochs: last_k
    claim: better
    algorithm: ddpg
    versus: [a2c, trpo, ppo1, ppo2]
    note: >-
      'third best' of seven behind SAC and TD3: above the four on-policy algorithms.
  - id: cheetah-pybullet-ddpg-better-j-late
    section: "4.1.3"
    figure: "4.11"
    quote: >-
      On the PyBullet version, however, it reaches one of the best results and even outperforms SAC on the later epochs.
    study: general
    environment: pybullet/cheetah
    metric: discounted_return
    epochs: last_k
    claim: better
    algorithm: ddpg
    versus: [sac]
  - id: cheetah-pybullet-ddpg-worse-r-final
    section: "4.1.3"
    figure: "4.12"
    quote: >-
      especially at the final epochs where DDPG ends up in the second to last spot only followed by A2C
    study: general
    environment: pybullet/cheetah
    metric: return
    epochs: final
    claim: worse
    algorithm: ddpg
    versus: [trpo, ppo1, ppo2, td3, sac]
  - id: cheetah-dmc-ddpg-worse-r-final
    section: "4.1.3"
    figure: "4.12"
    quote: >-
      Roughly the same is the case for the DeepMind version of Cheetah, although the variance for the undiscounted return is lower here.
    study: general
    environment: dmc/cheetah
    metric: return
    epochs: final
    claim: worse
    algorithm: ddpg
    versus: [trpo, ppo1, ppo2, td3, sac]
    note: >-
      'the same' read as DDPG second to last on R at the final epochs, as on PyBullet Cheetah.
  - id: cheetah-gym-td3-underestimates-v
    section: "4.1.3"
    figure: "4.13"
    quote: >-
      We can see that TD3 and SAC heavily underestimate the expected values for Gym Cheetah, which can be attributed to the Double Q-Learning trick.
    study: general
    environment: gym/cheetah
    metric: value_estimate
    epochs: {from: 1, to: 50}
    claim: underestimates
    algorithm: td3
    note: >-
      the thesis adds that TD3's estimate on Gym Cheetah explodes for a short time (in a less drastic way) at later epochs; the window, epochs 1-50, leaves those out.
  - id: cheetah-gym-sac-underestimates-v
    section: "4.1.3"
    figure: "4.13"
    quote: >-
      We can see that TD3 and SAC heavily underestimate the expected values for Gym Cheetah, which can be attributed to the Double Q-Learning trick.
    study: general
    environment: gym/cheetah
    metric: value_estimate
    epochs: last_k
    claim: underestimates
    algorithm: sac
  - id: cheetah-dmc-td3-underestimates-v
    section: "4.1.3"
    figure: "4.13"
    quote: >-
      This behavior can also be observed for DeepMind Cheetah except for the evaluations on some of the later epochs where the value function estimate is exploding for SAC for a short time.
    study: general
    environment: dmc/cheetah
    metric: value_estimate
    epochs: last_k
    claim: underestimates
    algorithm: td3
  - id: cheetah-dmc-sac-underestimates-v
    section: "4.1.3"
    figure: "4.13"
    quote: >-
      This behavior can also be observed for DeepMind Cheetah except for the evaluations on some of the later epochs where the value function estimate is exploding for SAC for a short time.
    study: general
    environment: dmc/cheetah
    metric: value_estimate
    epochs: {from: 1, to: 50}
    claim: underestimates
    algorithm: sac
    note: >-
      SAC's estimate explodes on some later epochs; the window, epochs 1-50, leaves those out.
  - id: cheetah-pybullet-sac-underestimates-v
    section: "4.1.3"
    figure: "4.13"
    quote: >-
      The same happens for SAC on PyBullet Cheetah and also in a less drastic way for TD3 on PyBullet and Gym Cheetah.
    study: general
    environment: pybullet/cheetah
    metric: value_estimate
    epochs: {from: 1, to: 50}
    claim: underestimates
    algorithm: sac
    note: >-
      'the same' read as underestimation apart from short explosions at later epochs; the window, epochs 1-50, leaves those out.
  - id: cheetah-pybullet-td3-underestimates-v
    section: "4.1.3"
    figure: "4.13"
    quote: >-
      The same happens for SAC on PyBullet Cheetah and also in a less drastic way for TD3 on PyBullet and Gym Cheetah.
    study: general
    environment: pybullet/cheetah
    metric: value_estimate
    epochs: {from: 1, to: 50}
    claim: underestimates
    algorithm: td3
    note: >-
      'the same' read as underestimation apart from short explosions at later epochs; the window, epochs 1-50, leaves those out.
  - id: cheetah-gym-ppo1-worse-entropy
    section: "4.1.3"
    figure: "4.14"
    quote: >-
      The PPO algorithms generally decrease their entropy faster than the other two batch algorithms, which is the case for all three benchmark libraries.
    study: general
    environment: gym/cheetah
    metric: entropy
    epochs: last_k
    claim: worse
    algorithm: ppo1
    versus: [a2c, trpo]
    note: >-
      entropies that decrease gradually, the PPOs' faster: read as a lower entropy than A2C's and TRPO's at the later epochs, where the gap is widest.
  - id: cheetah-gym-ppo2-worse-entropy
    section: "4.1.3"
    figure: "4.14"
    quote: >-
      The PPO algorithms generally decrease their entropy faster than the other two batch algorithms, which is the case for all three benchmark libraries.
    study: general
    environment: gym/cheetah
    metric: entropy
    epochs: last_k
    claim: worse
    algorithm: ppo2
    versus: [a2c, trpo]
    note: >-
      entropies that decrease gradually, the PPOs' faster: read as a lower entropy than A2C's and TRPO's at the later epochs, where the gap is widest.
  - id: cheetah-pybullet-ppo1-worse-entropy
    section: "4.1.3"
    figure: "4.14"
    quote: >-
      The PPO algorithms generally decrease their entropy faster than the other two batch algorithms, which is the case for all three benchmark libraries.
    study: general
    environment: pybullet/cheetah
    metric: entropy
    epochs: last_k
    claim: worse
    algorithm: ppo1
    versus: [a2c, trpo]
    note: >-
      entropies that decrease gradually, the PPOs' faster: read as a lower entropy than A2C's and TRPO's at the later epochs, where the gap is widest.
  - id: cheetah-pybullet-ppo2-worse-entropy
    section: "4.1.3"
    figure: "4.14"
    quote: >-
      The PPO algorithms generally decrease their entropy faster than the other two batch algorithms, which is the case for all three benchmark libraries.
    study: general
    environment: pybullet/cheetah
    metric: entropy
    epochs: last_k
    claim: worse
    algorithm: ppo2
    versus: [a2c, trpo]
    note: >-
      entropies that decrease gradually, the PPOs' faster: read as a lower entropy than A2C's and TRPO's at the later epochs, where the gap is widest.
  - id: cheetah-dmc-ppo1-worse-entropy
    section: "4.1.3"
    figure: "4.14"
    quote: >-
      The PPO algorithms generally decrease their entropy faster than the other two batch algorithms, which is the case for all three benchmark libraries.
    study: general
    environment: dmc/cheetah
    metric: entropy
    epochs: last_k
    claim: worse
    algorithm: ppo1
    versus: [a2c, trpo]
    note: >-
      entropies that decrease gradually, the PPOs' faster: read as a lower entropy than A2C's and TRPO's at the later epochs, where the gap is widest.
  - id: cheetah-dmc-ppo2-worse-entropy
    section: "4.1.3"
    figure: "4.14"
    quote: >-
      The PPO algorithms generally decrease their entropy faster than the other two batch algorithms, which is the case for all three benchmark libraries.
    study: general
    environment: dmc/cheetah
    metric: entropy
    epochs: last_k
    claim: worse
    algorithm: ppo2
    versus: [a2c, trpo]
    note: >-
      entropies that decrease gradually, the PPOs' faster: read as a lower entropy than A2C's and TRPO's at the later epochs, where the gap is widest.

  # Section 4.1.4
  - id: ant-gym-td3-best-j
    section: "4.1.4"
    figure: "4.15"
    quote: >-
      it reaches by far the best performance on Gym Ant
    study: general
    environment: gym/ant
    metric: discounted_return
    epochs: last_k
    claim: best
    algorithm: td3
  - id: ant-pybullet-td3-better-j
    section: "4.1.4"
    figure: "4.15"
    quote: >-
      is also among the top algorithms for the PyBullet version only challenged by SAC, which also has varying results
    study: general
    environment: pybullet/ant
    metric: discounted_return
    epochs: last_k
    claim: better
    algorithm: td3
    versus: [a2c, trpo, ppo1, ppo2, ddpg]
    note: >-
      TD3 'among the top algorithms ... only challenged by SAC' read as TD3 and SAC the top two on PyBullet Ant, each above the five others; their order is not stated.
  - id: ant-pybullet-sac-better-j
    section: "4.1.4"
    figure: "4.15"
    quote: >-
      is also among the top algorithms for the PyBullet version only challenged by SAC, which also has varying results
    study: general
    environment: pybullet/ant
    metric: discounted_return
    epochs: last_k
    claim: better
    algorithm: sac
    versus: [a2c, trpo, ppo1, ppo2, ddpg]
    note: >-
      TD3 'among the top algorithms ... only challenged by SAC' read as TD3 and SAC the top two on PyBullet Ant, each above the five others; their order is not stated.
  - id: ant-gym-sac-better-j
    section: "4.1.4"
    figure: "4.15"
    quote: >-
      It is the second best performing algorithm on Gym Ant, but considerably trails behind TD3.
    study: general
    environment: gym/ant
    metric: discounted_return
    epochs: last_k
    claim: better
    algorithm: sac
    versus: [a2c, trpo, ppo1, ppo2, ddpg]
    note: >-
      'second best' behind TD3 (ant-gym-td3-best-j): above the five others.
  - id: ant-dmc-sac-best-j
    section: "4.1.4"
    figure: "4.15"
    quote: >-
      For the DeepMind implementation, however, it accomplishes the highest  $J$  values by a wide margin.
    study: general
    environment: dmc/ant
    metric: discounted_return
    epochs: last_k
    claim: best
    algorithm: sac
  - id: ant-gym-trpo-worse-j-early
    section: "4.1.4"
    figure: "4.15"
    quote: >-
      For TRPO, the achieved discounted returns are generally lower, especially at the early epochs.
    study: general
    environment: gym/ant
    metric: discounted_return
    epochs: {from: 1, to: 20}
    claim: worse
    algorithm: trpo
    versus: [ppo1, ppo2]
    note: >-
      follows 'The two PPO implementations ... reach a decent performance for all three libraries': read as TRPO below PPO1 and PPO2 on each library over epochs 1-20.
  - id: ant-pybullet-trpo-worse-j-early
    section: "4.1.4"
    figure: "4.15"
    quote: >-
      For TRPO, the achieved discounted returns are generally lower, especially at the early epochs.
    study: general
    environment: pybullet/ant
    metric: discounted_return
    epochs: {from: 1, to: 20}
    claim: worse
    algorithm: trpo
    versus: [ppo1, ppo2]
    note: >-
      follows 'The two PPO implementations ... reach a decent performance for all three libraries': read as TRPO below PPO1 and PPO2 on each library over epochs 1-20.
  - id: ant-dmc-trpo-worse-j-early
    section: "4.1.4"
    figure: "4.15"
    quote: >-
      For TRPO, the achieved discounted returns are generally lower, especially at the early epochs.
    study: general
    environment: dmc/ant
    metric: discounted_return
    epochs: {from: 1, to: 20}
    claim: worse
    algorithm: trpo
    versus: [ppo1, ppo2]
    note: >-
      follows 'The two PPO implementations ... reach a decent performance for all three libraries': read as TRPO below PPO1 and PPO2 on each library over epochs 1-20.
  - id: ant-dmc-trpo-better-j-late
    section: "4.1.4"
    figure: "4.15"
    quote: >-
      Later during the training process, it catches up to the other algorithms and even outperforms all of them except SAC on DeepMind Ant.
    study: general
    environment: dmc/ant
    metric: discounted_return
    epochs: last_k
    claim: better
    algorithm: trpo
    versus: [a2c, ppo1, ppo2, ddpg, td3]
  - id: ant-pybullet-a2c-worst-j
    section: "4.1.4"
    figure: "4.15"
    quote: >-
      A2C accomplishes the worst overall results, but can keep up with the other algorithms for the Gym version of Ant.
    study: general
    environment: pybullet/ant
    metric: discounted_return
    epochs: last_k
    claim: worst
    algorithm: a2c
    note: >-
      'worst overall' read on PyBullet and DeepMind Ant; Gym Ant is the stated exception.
  - id: ant-dmc-a2c-worst-j
    section: "4.1.4"
    figure: "4.15"
    quote: >-
      A2C accomplishes the worst overall results, but can keep up with the other algorithms for the Gym version of Ant.
    study: general
    environment: dmc/ant
    metric: discounted_return
    epochs: last_k
    claim: worst
    algorithm: a2c
    note: >-
      'worst overall' read on PyBullet and DeepMind Ant; Gym Ant is the stated exception.
  - id: ant-pybullet-ddpg-worst-r
    section: "4.1.4"
    figure: "4.16"
    quote: >-
      The same is the case for PyBullet Ant with the only exception being DDPG, which accomplishes the worst undiscounted return values
    study: general
    environment: pybullet/ant
    metric: return
    epochs: last_k
    claim: worst
    algorithm: ddpg
  - id: ant-pybullet-ddpg-better-j
    section: "4.1.4"
    figure: "4.15"
    quote: >-
      although it seemingly outperformed A2C and TRPO when looking at the discounted returns
    study: general
    environment: pybullet/ant
    metric: discounted_return
    epochs: last_k
    claim: better
    algorithm: ddpg
    versus: [a2c, trpo]
  - id: ant-gym-a2c-overestimates-v
    section: "4.1.4"
    figure: "4.17"
    quote: >-
      with only A2C slightly overestimating the expected values on Gym Ant (see Figure 4.17)
    study: general
    environment: gym/ant
    metric: value_estimate
    epochs: last_k
    claim: overestimates
    algorithm: a2c
  - id: ant-gym-td3-underestimates-v
    section: "4.1.4"
    figure: "4.17"
    quote: >-
      TD3 tends to underestimate the values instead, especially on Gym Ant.
    study: general
    environment: gym/ant
    metric: value_estimate
    epochs: last_k
    claim: underestimates
    algorithm: td3
  - id: ant-dmc-sac-underestimates-v
    section: "4.1.4"
    figure: "4.17"
    quote: >-
      SAC, as the other algorithm that uses the Double Q-Learning trick, also shows tendencies of underestimation, but sometimes has big spikes in the value function output.
    study: general
    environment: dmc/ant
    metric: value_estimate
    epochs: last_k
    claim: underestimates
    algorithm: sac
    note: >-
      read on DeepMind Ant, where the spikes happen only twice; on Gym Ant they are present throughout ('tremendous confidence intervals') and PyBullet Ant is not discussed, so neither is encoded.
  - id: ant-pybullet-ddpg-worst-length
    section: "4.1.4"
    figure: "4.18"
    quote: >-
      a much more unstable behavior with lower average episode lengths with high variance
    study: general
    environment: pybullet/ant
    metric: length
    epochs: last_k
    claim: worst
    algorithm: ddpg
    note: >-
      the sentence begins 'The only exception to this forms DDPG, which has' before the caption of Figure 4.17: on PyBullet Ant, where 'nearly all algorithms reach the maximum of 1000 timesteps per episode very fast'.
  - id: ant-gym-ppo1-worse-r
    section: "4.1.4"
    figure: "4.16"
    quote: >-
      For the Gym implementation of Ant, we can see that PPO1 converges to a local optimum that achieves high episode lengths very fast, but does not lead to high returns as they can be observed for TD3.
    study: general
    environment: gym/ant
    metric: return
    epochs: last_k
    claim: worse
    algorithm: ppo1
    versus: [td3]
    note: >-
      stands in the paragraph on Figure 4.18; 'returns' read as the undiscounted R of Figure 4.16 (TD3 above PPO1 on J is implied by ant-gym-td3-best-j).
  - id: ant-dmc-a2c-better-entropy
    section: "4.1.4"
    figure: "4.19"
    quote: >-
      For the DeepMind version, A2C and TRPO decrease the entropy of their policies much slower than the two PPO versions and therefore still do a lot of exploration at the later epochs.
    study: general
    environment: dmc/ant
    metric: entropy
    epochs: last_k
    claim: better
    algorithm: a2c
    versus: [ppo1, ppo2]
  - id: ant-dmc-trpo-better-entropy
    section: "4.1.4"
    figure: "4.19"
    quote: >-
      For the DeepMind version, A2C and TRPO decrease the entropy of their policies much slower than the two PPO versions and therefore still do a lot of exploration at the later epochs.
    study: general
    environment: dmc/ant
    metric: entropy
    epochs: last_k
    claim: better
    algorithm: trpo
    versus: [ppo1, ppo2]

  # Section 4.2.1
  - id: norm-hopper-gym-a2c-better-j
    section: "4.2.1"
    figure: "4.20"
    quote: >-
      We can see that the performance is considerably improved for the Gym environment, but the variance is also increased in the process.
    study: normalization
    environment: gym/hopper
    metric: discounted_return
    epochs: last_k
    claim: normalization_better
    algorithm: a2c
  - id: norm-hopper-pybullet-a2c-better-j
    section: "4.2.1"
    figure: "4.20"
    quote: >-
      For PyBullet Hopper, the results are similar in terms of the undiscounted return, but seem to improve for the discounted case.
    study: normalization
    environment: pybullet/hopper
    metric: discounted_return
    epochs: last_k
    claim: normalization_better
    algorithm: a2c
  - id: norm-hopper-dmc-a2c-better-j
    section: "4.2.1"
    figure: "4.20"
    quote: >-
      The observed returns on the DeepMind version of Hopper are very low for A2C with and without input normalization, although the normalization leads to very slight improvements with high variance.
    study: normalization
    environment: dmc/hopper
    metric: discounted_return
    epochs: last_k
    claim: normalization_better
    algorithm: a2c
    note: >-
      'very slight improvements': directional, but small against the high variance.
  - id: norm-hopper-gym-trpo-better-j
    section: "4.2.1"
    figure: "4.21"
    quote: >-
      Looking at the normalization impact for TRPO, we can see clear improvements for Gym Hopper (see Figure 4.21).
    study: normalization
    environment: gym/hopper
    metric: discounted_return
    epochs: last_k
    claim: normalization_better
    algorithm: trpo
  - id: norm-hopper-pybullet-trpo-worse-r
    section: "4.2.1"
    figure: "4.21"
    quote: >-
      but the undiscounted return values seem worse in the mean by a small margin
    study: normalization
    environment: pybullet/hopper
    metric: return
    epochs: last_k
    claim: normalization_worse
    algorithm: trpo
  - id: norm-hopper-dmc-trpo-better-j
    section: "4.2.1"
    figure: "4.21"
    quote: >-
      For DeepMind Hopper, the normalization leads to better mean returns, but the variance is drastically increased so that those results have to be taken with caution.
    study: normalization
    environment: dmc/hopper
    metric: discounted_return
    epochs: last_k
    claim: normalization_better
    algorithm: trpo
  - id: norm-hopper-gym-ppo1-better-j-early
    section: "4.2.1"
    figure: "4.22"
    quote: >-
      The normalization seems to improve the learning behavior in the earlier epochs, but leads to lower final values at the later epochs.
    study: normalization
    environment: gym/hopper
    metric: discounted_return
    epochs: {from: 1, to: 70}
    claim: normalization_better
    algorithm: ppo1
    note: >-
      on Gym Hopper, read for both PPO1 and PPO2 (the paragraph treats them together); 'earlier epochs' read as epochs 1-70 of 350.
  - id: norm-hopper-gym-ppo2-better-j-early
    section: "4.2.1"
    figure: "4.22"
    quote: >-
      The normalization seems to improve the learning behavior in the earlier epochs, but leads to lower final values at the later epochs.
    study: normalization
    environment: gym/hopper
    metric: discounted_return
    epochs: {from: 1, to: 70}
    claim: normalization_better
    algorithm: ppo2
    note: >-
      on Gym Hopper, read for both PPO1 and PPO2 (the paragraph treats them together); 'earlier epochs' read as epochs 1-70 of 350.
  - id: norm-hopper-gym-ppo1-worse-j-late
    section: "4.2.1"
    figure: "4.22"
    quote: >-
      The normalization seems to improve the learning behavior in the earlier epochs, but leads to lower final values at the later epochs.
    study: normalization
    environment: gym/hopper
    metric: discounted_return
    epochs: last_k
    claim: normalization_worse
    algorithm: ppo1
    note: >-
      on Gym Hopper, read for both PPO1 and PPO2 (the paragraph treats them together).
  - id: norm-hopper-gym-ppo2-worse-j-late
    section: "4.2.1"
    figure: "4.22"
    quote: >-
      The normalization seems to improve the learning behavior in the earlier epochs, but leads to lower final values at the later epochs.
    study: normalization
    environment: gym/hopper
    metric: discounted_return
    epochs: last_k
    claim: normalization_worse
    algorithm: ppo2
    note: >-
      on Gym Hopper, read for both PPO1 and PPO2 (the paragraph treats them together).
  - id: norm-hopper-pybullet-ppo2-better-j
    section: "4.2.1"
    figure: "4.22"
    quote: >-
      For PPO2, however, normalized inputs lead to moderately higher returns, but again with high variance.
    study: normalization
    environment: pybullet/hopper
    metric: discounted_return
    epochs: last_k
    claim: normalization_better
    algorithm: ppo2
  - id: norm-hopper-dmc-ppo1-better-j
    section: "4.2.1"
    figure: "4.22"
    quote: >-
      For DeepMind Hopper, the performance can be increased tremendously both for PPO1 and 2.
    study: normalization
    environment: dmc/hopper
    metric: discounted_return
    epochs: last_k
    claim: normalization_better
    algorithm: ppo1
  - id: norm-hopper-dmc-ppo2-better-j
    section: "4.2.1"
    figure: "4.22"
    quote: >-
      For DeepMind Hopper, the performance can be increased tremendously both for PPO1 and 2.
    study: normalization
    environment: dmc/hopper
    metric: discounted_return
    epochs: last_k
    claim: normalization_better
    algorithm: ppo2

  # Section 4.2.2
  - id: norm-walker-gym-a2c-better-j
    section: "4.2.2"
    figure: "4.23"
    quote: >-
      On the Walker task, we can see that A2C can achieve considerable performance gains by using input normalization (Figure 4.23), both for Gym and DeepMind Walker.
    study: normalization
    environment: gym/walker
    metric: discounted_return
    epochs: last_k
    claim: normalization_better
    algorithm: a2c
  - id: norm-walker-dmc-a2c-better-j
    section: "4.2.2"
    figure: "4.23"
    quote: >-
      On the Walker task, we can see that A2C can achieve considerable performance gains by using input normalization (Figure 4.23), both for Gym and DeepMind Walker.
    study: normalization
    environment: dmc/walker
    metric: discounted_return
    epochs: last_k
    claim: normalization_better
    algorithm: a2c
  - id: norm-walker-pybullet-a2c-worse-j
    section: "4.2.2"
    figure: "4.23"
    quote: >-
      The PyBullet variant paints a different picture when looking at the discounted return. Here, the normalization seems to worsen the results.
    study: normalization
    environment: pybullet/walker
    metric: discounted_return
    epochs: last_k
    claim: normalization_worse
    algorithm: a2c
  - id: norm-walker-gym-trpo-better-j
    section: "4.2.2"
    figure: "4.24"
    quote: >-
      TRPO can also substantially increase its achieved returns by using normalized inputs on the Gym variant of Walker (see Figure 4.24).
    study: normalization
    environment: gym/walker
    metric: discounted_return
    epochs: last_k
    claim: normalization_better
    algorithm: trpo
  - id: norm-walker-gym-ppo1-better-j
    section: "4.2.2"
    figure: "4.25"
    quote: >-
      When looking at the returns of the two PPO variants on Gym and PyBullet Walker (Figure 4.25), we can see that input normalization leads to higher performances, but also higher variances.
    study: normalization
    environment: gym/walker
    metric: discounted_return
    epochs: last_k
    claim: normalization_better
    algorithm: ppo1
  - id: norm-walker-gym-ppo2-better-j
    section: "4.2.2"
    figure: "4.25"
    quote: >-
      When looking at the returns of the two PPO variants on Gym and PyBullet Walker (Figure 4.25), we can see that input normalization leads to higher performances, but also higher variances.
    study: normalization
    environment: gym/walker
    metric: discounted_return
    epochs: last_k
    claim: normalization_better
    algorithm: ppo2
  - id: norm-walker-pybullet-ppo1-better-j
    section: "4.2.2"
    figure: "4.25"
    quote: >-
      When looking at the returns of the two PPO variants on Gym and PyBullet Walker (Figure 4.25), we can see that input normalization leads to higher performances, but also higher variances.
    study: normalization
    environment: pybullet/walker
    metric: discounted_return
    epochs: last_k
    claim: normalization_better
    algorithm: ppo1
  - id: norm-walker-pybullet-ppo2-better-j
    section: "4.2.2"
    figure: "4.25"
    quote: >-
      When looking at the returns of the two PPO variants on Gym and PyBullet Walker (Figure 4.25), we can see that input normalization leads to higher performances, but also higher variances.
    study: normalization
    environment: pybullet/walker
    metric: discounted_return
    epochs: last_k
    claim: normalization_better
    algorithm: ppo2
  - id: norm-walker-dmc-ppo1-better-j-final
    section: "4.2.2"
    figure: "4.25"
    quote: >-
      For the DeepMind version of Walker, we can say the same for PPO1 where not only the final returns are superior
    study: normalization
    environment: dmc/walker
    metric: discounted_return
    epochs: final
    claim: normalization_better
    algorithm: ppo1
  - id: norm-walker-dmc-ppo1-better-j-early
    section: "4.2.2"
    figure: "4.25"
    quote: >-
      but even the initial learning speed is a lot faster than without normalized inputs
    study: normalization
    environment: dmc/walker
    metric: discounted_return
    epochs: {from: 1, to: 70}
    claim: normalization_better
    algorithm: ppo1
    note: >-
      PPO1 on DeepMind Walker; 'initial learning speed' read as epochs 1-70 of 350.
  - id: norm-walker-dmc-ppo2-worse-j
    section: "4.2.2"
    figure: "4.25"
    quote: >-
      PPO2 does not show the same behavior. Here, the results of normalization are marginally worse.
    study: normalization
    environment: dmc/walker
    metric: discounted_return
    epochs: last_k
    claim: normalization_worse
    algorithm: ppo2

  # Section 4.2.3
  - id: norm-cheetah-gym-a2c-better-j
    section: "4.2.3"
    figure: "4.26"
    quote: >-
      A2C achieves higher returns on the Cheetah task for all three benchmark libraries when using input normalization (see Figure 4.26). This is the case for both the discounted and undiscounted case.
    study: normalization
    environment: gym/cheetah
    metric: discounted_return
    epochs: last_k
    claim: normalization_better
    algorithm: a2c
  - id: norm-cheetah-gym-a2c-better-r
    section: "4.2.3"
    figure: "4.26"
    quote: >-
      A2C achieves higher returns on the Cheetah task for all three benchmark libraries when using input normalization (see Figure 4.26). This is the case for both the discounted and undiscounted case.
    study: normalization
    environment: gym/cheetah
    metric: return
    epochs: last_k
    claim: normalization_better
    algorithm: a2c
  - id: norm-cheetah-pybullet-a2c-better-j
    section: "4.2.3"
    figure: "4.26"
    quote: >-
      A2C achieves higher returns on the Cheetah task for all three benchmark libraries when using input normalization (see Figure 4.26). This is the case for both the discounted and undiscounted case.
    study: normalization
    environment: pybullet/cheetah
    metric: discounted_return
    epochs: last_k
    claim: normalization_better
    algorithm: a2c
  - id: norm-cheetah-pybullet-a2c-better-r
    section: "4.2.3"
    figure: "4.26"
    quote: >-
      A2C achieves higher returns on the Cheetah task for all three benchmark libraries when using input normalization (see Figure 4.26). This is the case for both the discounted and undiscounted case.
    study: normalization
    environment: pybullet/cheetah
    metric: return
    epochs: last_k
    claim: normalization_better
    algorithm: a2c
  - id: norm-cheetah-dmc-a2c-better-j
    section: "4.2.3"
    figure: "4.26"
    quote: >-
      A2C achieves higher returns on the Cheetah task for all three benchmark libraries when using input normalization (see Figure 4.26). This is the case for both the discounted and undiscounted case.
    study: normalization
    environment: dmc/cheetah
    metric: discounted_return
    epochs: last_k
    claim: normalization_better
    algorithm: a2c
  - id: norm-cheetah-dmc-a2c-better-r
    section: "4.2.3"
    figure: "4.26"
    quote: >-
      A2C achieves higher returns on the Cheetah task for all three benchmark libraries when using input normalization (see Figure 4.26). This is the case for both the discounted and undiscounted case.
    study: normalization
    environment: dmc/cheetah
    metric: return
    epochs: last_k
    claim: normalization_better
    algorithm: a2c
  - id: norm-cheetah-gym-trpo-better-j
    section: "4.2.3"
    figure: "4.27"
    quote: >-
      The advantage becomes apparent when looking at Figure 4.27 where the achieved returns are substantially higher for the DeepMind and Gym environments.
    study: normalization
    environment: gym/cheetah
    metric: discounted_return
    epochs: last_k
    claim: normalization_better
    algorithm: trpo
  - id: norm-cheetah-dmc-trpo-better-j
    section: "4.2.3"
    figure: "4.27"
    quote: >-
      The advantage becomes apparent when looking at Figure 4.27 where the achieved returns are substantially higher for the DeepMind and Gym environments.
    study: normalization
    environment: dmc/cheetah
    metric: discounted_return
    epochs: last_k
    claim: normalization_better
    algorithm: trpo
  - id: norm-cheetah-pybullet-trpo-better-j
    section: "4.2.3"
    figure: "4.27"
    quote: >-
      For PyBullet Cheetah, the gains are very slim for both the discounted and also the undiscounted case.
    study: normalization
    environment: pybullet/cheetah
    metric: discounted_return
    epochs: last_k
    claim: normalization_better
    algorithm: trpo
    note: >-
      'very slim' gains: directional, but small.
  - id: norm-cheetah-pybullet-trpo-better-r
    section: "4.2.3"
    figure: "4.27"
    quote: >-
      For PyBullet Cheetah, the gains are very slim for both the discounted and also the undiscounted case.
    study: normalization
    environment: pybullet/cheetah
    metric: return
    epochs: last_k
    claim: normalization_better
    algorithm: trpo
    note: >-
      'very slim' gains: directional, but small.
  - id: norm-cheetah-gym-ppo1-better-j
    section: "4.2.3"
    figure: "4.28"
    quote: >-
      Both versions of PPO reach higher discounted and undiscounted returns on the Gym and DeepMind environments.
    study: normalization
    environment: gym/cheetah
    metric: discounted_return
    epochs: last_k
    claim: normalization_better
    algorithm: ppo1
  - id: norm-cheetah-gym-ppo1-better-r
    section: "4.2.3"
    figure: "4.28"
    quote: >-
      Both versions of PPO reach higher discounted and undiscounted returns on the Gym and DeepMind environments.
    study: normalization
    environment: gym/cheetah
    metric: return
    epochs: last_k
    claim: normalization_better
    algorithm: ppo1
  - id: norm-cheetah-gym-ppo2-better-j
    section: "4.2.3"
    figure: "4.28"
    quote: >-
      Both versions of PPO reach higher discounted and undiscounted returns on the Gym and DeepMind environments.
    study: normalization
    environment: gym/cheetah
    metric: discounted_return
    epochs: last_k
    claim: normalization_better
    algorithm: ppo2
  - id: norm-cheetah-gym-ppo2-better-r
    section: "4.2.3"
    figure: "4.28"
    quote: >-
      Both versions of PPO reach higher discounted and undiscounted returns on the Gym and DeepMind environments.
    study: normalization
    environment: gym/cheetah
    metric: return
    epochs: last_k
    claim: normalization_better
    algorithm: ppo2
  - id: norm-cheetah-dmc-ppo1-better-j
    section: "4.2.3"
    figure: "4.28"
    quote: >-
      Both versions of PPO reach higher discounted and undiscounted returns on the Gym and DeepMind environments.
    study: normalization
    environment: dmc/cheetah
    metric: discounted_return
    epochs: last_k
    claim: normalization_better
    algorithm: ppo1
  - id: norm-cheetah-dmc-ppo1-better-r
    section: "4.2.3"
    figure: "4.28"
    quote: >-
      Both versions of PPO reach higher discounted and undiscounted returns on the Gym and DeepMind environments.
    study: normalization
    environment: dmc/cheetah
    metric: return
    epochs: last_k
    claim: normalization_better
    algorithm: ppo1
  - id: norm-cheetah-dmc-ppo2-better-j
    section: "4.2.3"
    figure: "4.28"
    quote: >-
      Both versions of PPO reach higher discounted and undiscounted returns on the Gym and DeepMind environments.
    study: normalization
    environment: dmc/cheetah
    metric: discounted_return
    epochs: last_k
    claim: normalization_better
    algorithm: ppo2
  - id: norm-cheetah-dmc-ppo2-better-r
    section: "4.2.3"
    figure: "4.28"
    quote: >-
      Both versions of PPO reach higher discounted and undiscounted returns on the Gym and DeepMind environments.
    study: normalization
    environment: dmc/cheetah
    metric: return
    epochs: last_k
    claim: normalization_better
    algorithm: ppo2
  - id: norm-cheetah-pybullet-ppo1-better-j
    section: "4.2.3"
    figure: "4.28"
    quote: >-
      While normalized inputs work slightly better for PPO1, they lead to worse results for PPO2 with higher variance.
    study: normalization
    environment: pybullet/cheetah
    metric: discounted_return
    epochs: last_k
    claim: normalization_better
    algorithm: ppo1
  - id: norm-cheetah-pybullet-ppo2-worse-j
    section: "4.2.3"
    figure: "4.28"
    quote: >-
      While normalized inputs work slightly better for PPO1, they lead to worse results for PPO2 with higher variance.
    study: normalization
    environment: pybullet/cheetah
    metric: discounted_return
    epochs: last_k
    claim: normalization_worse
    algorithm: ppo2

  # Section 4.2.4
  - id: norm-ant-gym-a2c-better-j
    section: "4.2.4"
    figure: "4.29"
    quote: >-
      For A2C, the achieved  $J$  values are higher for normalized Gym Ant, but lower for normalized PyBullet Ant (see Figure 4.29).
    study: normalization
    environment: gym/ant
    metric: discounted_return
    epochs: last_k
    claim: normalization_better
    algorithm: a2c
  - id: norm-ant-pybullet-a2c-worse-j
    section: "4.2.4"
    figure: "4.29"
    quote: >-
      For A2C, the achieved  $J$  values are higher for normalized Gym Ant, but lower for normalized PyBullet Ant (see Figure 4.29).
    study: normalization
    environment: pybullet/ant
    metric: discounted_return
    epochs: last_k
    claim: normalization_worse
    algorithm: a2c
  - id: norm-ant-dmc-a2c-better-r
    section: "4.2.4"
    figure: "4.29"
    quote: >-
      since input normalization seems better for the DeepMind version, but worse for PyBullet and about equal for Gym Ant
    study: normalization
    environment: dmc/ant
    metric: return
    epochs: last_k
    claim: normalization_better
    algorithm: a2c
  - id: norm-ant-pybullet-a2c-worse-r
    section: "4.2.4"
    figure: "4.29"
    quote: >-
      since input normalization seems better for the DeepMind version, but worse for PyBullet and about equal for Gym Ant
    study: normalization
    environment: pybullet/ant
    metric: return
    epochs: last_k
    claim: normalization_worse
    algorithm: a2c
  - id: norm-ant-gym-trpo-worse-j
    section: "4.2.4"
    figure: "4.30"
    quote: >-
      For TRPO, the results on normalized Gym and PyBullet Ant not only are of higher variance, but also have lower mean.
    study: normalization
    environment: gym/ant
    metric: discounted_return
    epochs: last_k
    claim: normalization_worse
    algorithm: trpo
  - id: norm-ant-pybullet-trpo-worse-j
    section: "4.2.4"
    figure: "4.30"
    quote: >-
      For TRPO, the results on normalized Gym and PyBullet Ant not only are of higher variance, but also have lower mean.
    study: normalization
    environment: pybullet/ant
    metric: discounted_return
    epochs: last_k
    claim: normalization_worse
    algorithm: trpo
  - id: norm-ant-dmc-trpo-better-j
    section: "4.2.4"
    figure: "4.30"
    quote: >-
      On DeepMind Ant, however, input normalization leads to significantly better discounted and undiscounted returns, which can be seen in Figure 4.30.
    study: normalization
    environment: dmc/ant
    metric: discounted_return
    epochs: last_k
    claim: normalization_better
    algorithm: trpo
  - id: norm-ant-dmc-trpo-better-r
    section: "4.2.4"
    figure: "4.30"
    quote: >-
      On DeepMind Ant, however, input normalization leads to significantly better discounted and undiscounted returns, which can be seen in Figure 4.30.
    study: normalization
    environment: dmc/ant
    metric: return
    epochs: last_k
    claim: normalization_better
    algorithm: trpo
  - id: norm-ant-dmc-trpo-better-j-early
    section: "4.2.4"
    figure: "4.30"
    quote: >-
      Especially at the earlier epochs, the learning seems to happen a lot faster on this specific environment.
    study: normalization
    environment: dmc/ant
    metric: discounted_return
    epochs: {from: 1, to: 70}
    claim: normalization_better
    algorithm: trpo
    note: >-
      TRPO on DeepMind Ant; 'earlier epochs' read as epochs 1-70 of 350.
  - id: norm-ant-gym-ppo2-worse-j-late
    section: "4.2.4"
    figure: "4.31"
    quote: >-
      For Gym Ant, non-normalized inputs outperform normalized ones later during the training process in the case of PPO2
    study: normalization
    environment: gym/ant
    metric: discounted_return
    epochs: last_k
    claim: normalization_worse
    algorithm: ppo2
  - id: norm-ant-pybullet-ppo2-worse-j
    section: "4.2.4"
    figure: "4.31"
    quote: >-
      On the PyBullet environment, input normalization leads to drastically worse results for PPO2 and the same is the case for PPO1 to a lesser but still significant extent.
    study: normalization
    environment: pybullet/ant
    metric: discounted_return
    epochs: last_k
    claim: normalization_worse
    algorithm: ppo2
  - id: norm-ant-pybullet-ppo1-worse-j
    section: "4.2.4"
    figure: "4.31"
    quote: >-
      On the PyBullet environment, input normalization leads to drastically worse results for PPO2 and the same is the case for PPO1 to a lesser but still significant extent.
    study: normalization
    environment: pybullet/ant
    metric: discounted_return
    epochs: last_k
    claim: normalization_worse
    algorithm: ppo1
  - id: norm-ant-dmc-ppo1-better-r
    section: "4.2.4"
    figure: "4.31"
    quote: >-
      For DeepMind Ant, a contrary behavior can be observed, especially for the undiscounted return where normalized inputs increase the performance for both PPO versions.
    study: normalization
    environment: dmc/ant
    metric: return
    epochs: last_k
    claim: normalization_better
    algorithm: ppo1
  - id: norm-ant-dmc-ppo2-better-r
    section: "4.2.4"
    figure: "4.31"
    quote: >-
      For DeepMind Ant, a contrary behavior can be observed, especially for the undiscounted return where normalized inputs increase the performance for both PPO versions.
    study: normalization
    environment: dmc/ant
    metric: return
    epochs: last_k
    claim: normalization_better
    algorithm: ppo2

  # Section 4.3
  - id: net-hopper-gym-td3-big-better-j
    section: "4.3"
    figure: "4.32"
    quote: >-
      Both the discounted as well as the undiscounted return values are considerably higher for TD3 and SAC using the bigger network setup.
    study: network
    environment: gym/hopper
    metric: discounted_return
    epochs: last_k
    claim: big_better
    algorithm: td3
  - id: net-hopper-gym-td3-big-better-r
    section: "4.3"
    figure: "4.32"
    quote: >-
      Both the discounted as well as the undiscounted return values are considerably higher for TD3 and SAC using the bigger network setup.
    study: network
    environment: gym/hopper
    metric: return
    epochs: last_k
    claim: big_better
    algorithm: td3
  - id: net-hopper-gym-sac-big-better-j
    section: "4.3"
    figure: "4.32"
    quote: >-
      Both the discounted as well as the undiscounted return values are considerably higher for TD3 and SAC using the bigger network setup.
    study: network
    environment: gym/hopper
    metric: discounted_return
    epochs: last_k
    claim: big_better
    algorithm: sac
  - id: net-hopper-gym-sac-big-better-r
    section: "4.3"
    figure: "4.32"
    quote: >-
      Both the discounted as well as the undiscounted return values are considerably higher for TD3 and SAC using the bigger network setup.
    study: network
    environment: gym/hopper
    metric: return
    epochs: last_k
    claim: big_better
    algorithm: sac
  - id: net-hopper-gym-td3-big-better-j-early
    section: "4.3"
    figure: "4.32"
    quote: >-
      This improvement is not only expressed in better peak performances at the later epochs, but also in higher sample efficiency with faster initial learning speeds.
    study: network
    environment: gym/hopper
    metric: discounted_return
    epochs: {from: 1, to: 20}
    claim: big_better
    algorithm: td3
    note: >-
      TD3 and SAC on Gym Hopper; 'faster initial learning speeds' read as a higher mean J over epochs 1-20 (the later epochs are net-hopper-gym-*-big-better-j).
  - id: net-hopper-gym-sac-big-better-j-early
    section: "4.3"
    figure: "4.32"
    quote: >-
      This improvement is not only expressed in better peak performances at the later epochs, but also in higher sample efficiency with faster initial learning speeds.
    study: network
    environment: gym/hopper
    metric: discounted_return
    epochs: {from: 1, to: 20}
    claim: big_better
    algorithm: sac
    note: >-
      TD3 and SAC on Gym Hopper; 'faster initial learning speeds' read as a higher mean J over epochs 1-20 (the later epochs are net-hopper-gym-*-big-better-j).
  - id: net-hopper-gym-ddpg-big-better-j
    section: "4.3"
    figure: "4.32"
    quote: >-
      For DDPG, we can only see noticeable improvements in terms of average  $J$  while there is no clear better setup recognizable in the undiscounted case.
    study: network
    environment: gym/hopper
    metric: discounted_return
    epochs: last_k
    claim: big_better
    algorithm: ddpg
  - id: net-cheetah-gym-ddpg-big-better-j
    section: "4.3"
    figure: "4.33"
    quote: >-
      the network size seems to have big effects on the performance of DDPG, which is improved both in terms of discounted and undiscounted return
    study: network
    environment: gym/cheetah
    metric: discounted_return
    epochs: last_k
    claim: big_better
    algorithm: ddpg
  - id: net-cheetah-gym-ddpg-big-better-r
    section: "4.3"
    figure: "4.33"
    quote: >-
      the network size seems to have big effects on the performance of DDPG, which is improved both in terms of discounted and undiscounted return
    study: network
    environment: gym/cheetah
    metric: return
    epochs: last_k
    claim: big_better
    algorithm: ddpg
  - id: net-cheetah-gym-td3-big-better-j
    section: "4.3"
    figure: "4.33"
    quote: >-
      The same statement can be made about the other two algorithms which also show significantly higher  $J$  and  $R$  values over the whole training process.
    study: network
    environment: gym/cheetah
    metric: discounted_return
    epochs: {from: 1, to: 100}
    claim: big_better
    algorithm: td3
  - id: net-cheetah-gym-td3-big-better-r
    section: "4.3"
    figure: "4.33"
    quote: >-
      The same statement can be made about the other two algorithms which also show significantly higher  $J$  and  $R$  values over the whole training process.
    study: network
    environment: gym/cheetah
    metric: return
    epochs: {from: 1, to: 100}
    claim: big_better
    algorithm: td3
  - id: net-cheetah-gym-sac-big-better-j
    section: "4.3"
    figure: "4.33"
    quote: >-
      The same statement can be made about the other two algorithms which also show significantly higher  $J$  and  $R$  values over the whole training process.
    study: network
    environment: gym/cheetah
    metric: discounted_return
    epochs: {from: 1, to: 100}
    claim: big_better
    algorithm: sac
  - id: net-cheetah-gym-sac-big-better-r
    section: "4.3"
    figure: "4.33"
    quote: >-
      The same statement can be made about the other two algorithms which also show significantly higher  $J$  and  $R$  values over the whole training process.
    study: network
    environment: gym/cheetah
    metric: return
    epochs: {from: 1, to: 100}
    claim: big_better
    algorithm: sac
  - id: net-ant-gym-ddpg-big-better-j
    section: "4.3"
    figure: "4.34"
    quote: >-
      While nearly no learning behavior is achieved for neither of the three algorithms when using small networks, the bigger setup leads to decent results in terms of  $J$  and  $R$  (see Figure 4.34).
    study: network
    environment: gym/ant
    metric: discounted_return
    epochs: last_k
    claim: big_better
    algorithm: ddpg
  - id: net-ant-gym-ddpg-big-better-r
    section: "4.3"
    figure: "4.34"
    quote: >-
      While nearly no learning behavior is achieved for neither of the three algorithms when using small networks, the bigger setup leads to decent results in terms of  $J$  and  $R$  (see Figure 4.34).
    study: network
    environment: gym/ant
    metric: return
    epochs: last_k
    claim: big_better
    algorithm: ddpg
  - id: net-ant-gym-td3-big-better-j
    section: "4.3"
    figure: "4.34"
    quote: >-
      While nearly no learning behavior is achieved for neither of the three algorithms when using small networks, the bigger setup leads to decent results in terms of  $J$  and  $R$  (see Figure 4.34).
    study: network
    environment: gym/ant
    metric: discounted_return
    epochs: last_k
    claim: big_better
    algorithm: td3
  - id: net-ant-gym-td3-big-better-r
    section: "4.3"
    figure: "4.34"
    quote: >-
      While nearly no learning behavior is achieved for neither of the three algorithms when using small networks, the bigger setup leads to decent results in terms of  $J$  and  $R$  (see Figure 4.34).
    study: network
    environment: gym/ant
    metric: return
    epochs: last_k
    claim: big_better
    algorithm: td3
  - id: net-ant-gym-sac-big-better-j
    section: "4.3"
    figure: "4.34"
    quote: >-
      While nearly no learning behavior is achieved for neither of the three algorithms when using small networks, the bigger setup leads to decent results in terms of  $J$  and  $R$  (see Figure 4.34).
    study: network
    environment: gym/ant
    metric: discounted_return
    epochs: last_k
    claim: big_better
    algorithm: sac
  - id: net-ant-gym-sac-big-better-r
    section: "4.3"
    figure: "4.34"
    quote: >-
      While nearly no learning behavior is achieved for neither of the three algorithms when using small networks, the bigger setup leads to decent results in terms of  $J$  and  $R$  (see Figure 4.34).
    study: network
    environment: gym/ant
    metric: return
    epochs: last_k
    claim: big_better
    algorithm: sac
