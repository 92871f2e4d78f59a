$schema: "https://json-schema.org/draft/2020-12/schema"
description: >-
  The benchmark's configuration. Cross-references (a study naming an environment, algorithm or
  variant) and step-count divisibility are checked by drlbench.plan.config.check_config. Every
  `default:` here is filled in where the key is absent when the config is loaded
  (drlbench.plan.config.fill_defaults, as Snakemake's validate(config, schema, set_default=True)
  does), so that its readers read the key; a study's title defaults to its name. A default never
  depends on another key (a study's epoch_steps, an entry's threads and figures.groups do: their
  readers say so), so that an overlay merged after loading still takes effect.
type: object
additionalProperties: false
required: [protocol, cluster, studies, environments, algorithms, variants, scaling, statistics]
$defs:
  positive_int: {type: integer, minimum: 1}
  metric: {enum: [discounted_return, return, length, value_estimate, entropy]}
  name: {type: string, pattern: "^[a-z0-9][a-z0-9_]*$"}
  class:
    description: "a Stable-Baselines3 BaseAlgorithm subclass by its module path (package.module.Class): imported, never evaluated"
    type: string
    pattern: "^[A-Za-z_][A-Za-z0-9_]*(\\.[A-Za-z_][A-Za-z0-9_]*)+$"
  policy:
    description: >-
      the policy: a name the class accepts (its policy_aliases: MlpPolicy, the default, left out of the run's identity;
      RecurrentPPO's MlpLstmPolicy; not a MultiInputPolicy, which reads dict observations the protocol never gives), or a
      policy class by its module path (package.module.Class), imported, never evaluated; checked against the class before
      the first job (drlbench.protocol.algorithm_classes)
    type: string
    pattern: "^[A-Za-z_][A-Za-z0-9_]*(\\.[A-Za-z_][A-Za-z0-9_]*)*$"
  policy_type:
    description: "what the protocol measures of the policy: a name of drlbench.plan.registry.POLICY_TYPES (checked there); required for a class outside the registry's table"
    type: string
  normalize:
    description: "false; true (VecNormalize on observations, clip 10); or {clip_obs, min_var}: (obs - mean) / sqrt(max(var, min_var)), clipped (Stable Baselines 2's DDPG)"
    oneOf:
      - {type: boolean}
      - type: object
        additionalProperties: false
        required: [clip_obs, min_var]
        properties:
          clip_obs: {type: number, exclusiveMinimum: 0}
          min_var: {type: number, minimum: 0}
  time_limits:
    description: "terminal: every episode end is terminal, the time limit's included (Stable Baselines 2); bootstrap: SB3 bootstraps at truncation"
    enum: [terminal, bootstrap]
  algorithm:
    type: object
    additionalProperties: false
    required: [class, n_envs, normalize, time_limits, hyperparameters]
    properties:
      class: {$ref: "#/$defs/class"}
      policy: {$ref: "#/$defs/policy"}
      policy_type: {$ref: "#/$defs/policy_type"}
      n_envs: {$ref: "#/$defs/positive_int"}
      normalize: {$ref: "#/$defs/normalize"}
      time_limits: {$ref: "#/$defs/time_limits"}
      hyperparameters: {$ref: "#/$defs/hyperparameters"}
      threads:
        description: "torch threads of this algorithm's training jobs (default: protocol.threads); part of a run's identity, so a change makes new runs"
        $ref: "#/$defs/positive_int"
      scale_like:
        description: "another algorithm whose scaling.algorithms overrides this one takes when scaling is enabled (a user's class scaled as sac); never part of a run's identity"
        $ref: "#/$defs/name"
      variants:
        description: "this algorithm's own overrides for named variants, merged after the variant's"
        type: object
        default: {}
        propertyNames: {$ref: "#/$defs/name"}
        additionalProperties: {$ref: "#/$defs/algorithm_override"}
  algorithm_override:
    type: object
    additionalProperties: false
    properties:
      class: {$ref: "#/$defs/class"}
      policy: {$ref: "#/$defs/policy"}
      policy_type: {$ref: "#/$defs/policy_type"}
      n_envs: {$ref: "#/$defs/positive_int"}
      normalize: {$ref: "#/$defs/normalize"}
      time_limits: {$ref: "#/$defs/time_limits"}
      hyperparameters: {$ref: "#/$defs/hyperparameters"}
      threads: {$ref: "#/$defs/positive_int"}
  schedule:
    description: "a positive number, or {schedule: linear, initial: x} for x * progress_remaining"
    oneOf:
      - {type: number, exclusiveMinimum: 0}
      - type: object
        additionalProperties: false
        required: [schedule, initial]
        properties:
          schedule: {enum: [linear]}
          initial: {type: number, exclusiveMinimum: 0}
  hyperparameters:
    description: "keyword arguments of the class; policy, env, seed and device are not among them (drlbench.plan.config.NOT_HYPERPARAMETERS says where each is set)"
    type: object
    propertyNames: {type: string, pattern: "^[a-z][a-z0-9_]*$"}
    properties:
      learning_rate: {$ref: "#/$defs/schedule"}
      critic_learning_rate: {$ref: "#/$defs/schedule"}
      clip_range: {$ref: "#/$defs/schedule"}
      action_noise:
        type: object
        additionalProperties: false
        required: [type, sigma]
        properties:
          type: {enum: [normal]}
          sigma: {type: number, exclusiveMinimum: 0}
      policy_kwargs:
        type: object
        properties:
          activation_fn: {enum: [relu, tanh, elu, leaky_relu]}
          optimizer_class: {enum: [adam, adam_tf_like, rmsprop, rmsprop_tf_like]}
          optimizer_kwargs:
            type: object
            additionalProperties: {type: number}
      max_grad_norm: {oneOf: [{type: number, exclusiveMinimum: 0}, {type: "null"}]}
      n_steps: {$ref: "#/$defs/positive_int"}
      batch_size: {$ref: "#/$defs/positive_int"}
      n_epochs: {$ref: "#/$defs/positive_int"}
      buffer_size: {$ref: "#/$defs/positive_int"}
      learning_starts: {type: integer, minimum: 0}
      train_freq: {$ref: "#/$defs/positive_int"}
      gradient_steps: {$ref: "#/$defs/positive_int"}
      n_critic_updates: {$ref: "#/$defs/positive_int"}
      gamma: {type: number, exclusiveMinimum: 0, maximum: 1}
properties:
  select_studies:
    description: "run only these studies (default: all of `studies`)"
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: string}
  partial:
    description: "build aggregates, figures and report from the finished runs only, under results/partial/, training nothing"
    type: boolean
    default: false
  statistics:
    description: "the report's tests and aggregates beyond the thesis's intervals (drlbench.analysis)"
    type: object
    additionalProperties: false
    required: [alpha, power, published_study, last_fraction, bands, run_percentiles, bootstrap, reference_scores]
    properties:
      published_study: {type: string, description: "the study whose runs the report sets beside the published numbers"}
      alpha: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      power: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      last_fraction:
        description: >-
          "the later epochs" of a study, as a fraction of its epochs: its last max(1, round(last_fraction x
          epochs)) epochs (halves up; drlbench.plan.config.last_k_of), read by the comparisons' "last k" window,
          the claims' last_k and the report; the thesis: 0.1 (10 of 100 epochs, 35 of the normalization study's 350)
        type: number
        exclusiveMinimum: 0
        maximum: 1
      bands:
        type: array
        minItems: 1
        uniqueItems: true
        items: {enum: [confidence, runs]}
      run_percentiles:
        type: array
        minItems: 2
        maxItems: 2
        items: {type: number, minimum: 0, maximum: 100}
      bootstrap:
        type: object
        additionalProperties: false
        required: [resamples, seed]
        properties:
          resamples: {type: integer, minimum: 100}
          seed: {type: integer, minimum: 0}
      reference_scores:
        description: "per environment: the score that normalizes to 1, and where it comes from"
        type: object
        additionalProperties:
          type: object
          additionalProperties: false
          required: [score, source]
          properties:
            score: {type: number}
            source: {type: string, minLength: 1}
  cluster:
    description: "execution on a cluster, never part of a run's identity (drlbench.plan.resources, drlbench.jobs.allocation)"
    type: object
    additionalProperties: false
    required: [max_runtime, checkpoint_every, stop_before, cores, jobs]
    properties:
      cores:
        description: "cores the cluster gives this workflow at once: the plan's makespan (a job holds its threads' cores)"
        $ref: "#/$defs/positive_int"
      jobs:
        description: "jobs at once: the plan's makespan; keep it equal to the SLURM profile's `jobs:`"
        $ref: "#/$defs/positive_int"
      max_runtime:
        description: "minutes a train job asks for at most, on every attempt; at most the partition's MaxTime and the QOS's MaxWall"
        $ref: "#/$defs/positive_int"
      checkpoint_every:
        description: "minutes between checkpoints inside an epoch (at the first rollout after); an epoch boundary always checkpoints"
        type: number
        exclusiveMinimum: 0
      stop_before:
        description: "minutes before an allocation's end at which training checkpoints and its job requeues itself"
        type: number
        exclusiveMinimum: 0
      held_checks:
        description: >-
          status checks in a row a SLURM job may stay held (JobHeldAdmin, JobHeldUser, JobHoldMaxRequeue, a launch failure's
          requeue hold) before it is cancelled and retried as a failure (drlbench.jobs.slurm); the plugin checks every 40 s,
          10 s later each time no job finished, at most every 180 s: 45 checks are 30 minutes while jobs finish, about 2 hours
          while none do
        $ref: "#/$defs/positive_int"
        default: 45
      cpu_kind_features:
        description: >-
          SLURM node features (AvailableFeatures) that describe a CPU kind at this site, e.g. [icelake, zen3]: a run's later
          allocations and retries ask for those of the node it first ran on (--constraint, joined with '&'), so that every
          allocation of a run trains on one kind (drlbench.jobs.slurm, docs/cluster.md); a long run then requeues itself
          held for the status hook to set the constraint, which adds one status check (40 s to 3 min) to each requeue's
          wait. [] (the default): runs go to any node of their partition
        type: array
        items: {type: string, pattern: "^[A-Za-z0-9_.:+-]+$"}
        uniqueItems: true
        default: []
  protocol:
    type: object
    additionalProperties: false
    required: [epoch_steps, eval_steps, eval_envs, sac_entropy, entropy_samples, entropy_seed, threads, snapshots]
    properties:
      epoch_steps: {$ref: "#/$defs/positive_int"}
      eval_steps: {$ref: "#/$defs/positive_int"}
      eval_envs: {$ref: "#/$defs/positive_int"}
      sac_entropy:
        description: "SAC's entropy metric: gaussian (before the tanh, as Stable Baselines 2's policy exposes it) or squashed (Monte-Carlo, after it)"
        enum: [gaussian, squashed]
      entropy_samples: {$ref: "#/$defs/positive_int"}
      entropy_seed: {type: integer, minimum: 0}
      threads: {$ref: "#/$defs/positive_int"}
      snapshots:
        description: "which evaluation points keep a snapshot: all, final, or {every: k}"
        oneOf:
          - {enum: [all, final]}
          - type: object
            additionalProperties: false
            required: [every]
            properties: {every: {$ref: "#/$defs/positive_int"}}
  studies:
    type: object
    minProperties: 1
    propertyNames: {$ref: "#/$defs/name"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [environments, algorithms, variants, seeds, epochs]
      properties:
        title: {type: string, description: "the report's name of the study (default: the study's name, filled by drlbench.plan.config.fill_defaults)"}
        note: {type: string, default: ""}
        environments: {type: array, minItems: 1, uniqueItems: true, items: {type: string}}
        algorithms: {type: array, minItems: 1, uniqueItems: true, items: {type: string}}
        variants: {type: array, minItems: 1, uniqueItems: true, items: {type: string}}
        variants_for:
          description: "per environment and algorithm, the variants to run instead of `variants`"
          type: object
          default: {}
          additionalProperties:
            type: object
            additionalProperties: {type: array, minItems: 1, uniqueItems: true, items: {type: string}}
        epoch_steps: {$ref: "#/$defs/positive_int"}
        contenders:
          description: >-
            some of the study's algorithms, each set against all the others (Welch per contender, environment, metric and window,
            Holm within it) in the report's contenders chapter; none (the default): no contenders chapter
          type: array
          uniqueItems: true
          items: {type: string}
          default: []
        contrast:
          description: >-
            none (the default), or two of the study's variants: the report tabulates their final-epoch difference (first - second)
            with Welch's 95% interval (one variant alone is refused by drlbench.plan.config.check_config)
          type: array
          maxItems: 2
          uniqueItems: true
          items: {type: string}
          default: []
        figures:
          type: object
          additionalProperties: false
          default: {}
          properties:
            metrics: {type: array, minItems: 1, uniqueItems: true, items: {$ref: "#/$defs/metric"}, default: [discounted_return, return, length, value_estimate, entropy]}
            groups:
              description: "a figure per group of algorithms (default: one group, `all`, of the study's algorithms: drlbench.plan.products.figures_of)"
              type: object
              minProperties: 1
              propertyNames: {$ref: "#/$defs/name"}
              additionalProperties: {type: array, minItems: 1, uniqueItems: true, items: {type: string}}
            one_per_metric: {type: boolean, default: true}
        seeds:
          oneOf:
            - {$ref: "#/$defs/positive_int"}
            - {type: array, minItems: 1, uniqueItems: true, items: {type: integer, minimum: 0}}
        epochs: {$ref: "#/$defs/positive_int"}
  environments:
    type: object
    minProperties: 1
    propertyNames: {type: string, pattern: "^[a-z0-9_]+/[a-z0-9_]+$"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [id, fixed_horizon]
      properties:
        id: {type: string, minLength: 1}
        kwargs:
          description: "keyword arguments of gymnasium.make (plain values)"
          type: object
          additionalProperties: {type: [boolean, number, string]}
          default: {}
        wrappers:
          type: array
          default: []
          items:
            oneOf:
              - {type: string, enum: [flatten_observation, clip_action]}
              - type: object
                additionalProperties: false
                required: [time_limit]
                properties:
                  time_limit:
                    type: object
                    additionalProperties: false
                    required: [max_episode_steps]
                    properties: {max_episode_steps: {$ref: "#/$defs/positive_int"}}
        fixed_horizon: {type: boolean}
        thesis:
          type: object
          additionalProperties: false
          required: [id, obs_dim, act_dim]
          properties:
            id: {type: string}
            obs_dim: {$ref: "#/$defs/positive_int"}
            act_dim: {$ref: "#/$defs/positive_int"}
            note: {type: string}
  algorithms:
    type: object
    minProperties: 1
    propertyNames: {$ref: "#/$defs/name"}
    additionalProperties: {$ref: "#/$defs/algorithm"}
  variants:
    type: object
    minProperties: 1
    propertyNames: {$ref: "#/$defs/name"}
    additionalProperties: {$ref: "#/$defs/algorithm_override"}
  scaling:
    type: object
    additionalProperties: false
    required: [enabled]
    properties:
      enabled: {type: boolean}
      algorithms:
        type: object
        additionalProperties: {$ref: "#/$defs/algorithm_override"}
        default: {}
      variants:
        type: object
        additionalProperties: {$ref: "#/$defs/algorithm_override"}
        default: {}
