$schema: "https://json-schema.org/draft/2020-12/schema"
description: >-
  The thesis's comparative claims (Chapter 4), one entry per claim, evaluated by
  drlbench.analysis.claims on the results at hand. Cross-references (study, environment, algorithms that
  the study runs there) are checked against the configuration by drlbench.plan.thesis_claims.check_claims.
type: object
additionalProperties: false
required: [claims]
properties:
  claims:
    type: array
    minItems: 1
    items:
      type: object
      additionalProperties: false
      required: [id, section, quote, study, environment, metric, epochs, claim, algorithm]
      properties:
        id: {type: string, pattern: "^[a-z0-9][a-z0-9-]*$", description: "unique, stable: the report and its tests name claims by it"}
        section: {type: string, pattern: "^4(\\.[0-9]+)+$", description: "the thesis's section, e.g. 4.1.1"}
        figure: {type: string, pattern: "^4\\.[0-9]+$", description: "the thesis's figure the sentence reads off, e.g. 4.1"}
        quote: {type: string, minLength: 20, description: "the thesis's sentence (or the clause that makes the claim), verbatim"}
        study: {enum: [general, normalization, network]}
        environment: {type: string, pattern: "^(gym|pybullet|dmc)/(hopper|walker|cheetah|ant)$"}
        metric: {enum: [discounted_return, return, length, value_estimate, entropy]}
        epochs:
          description: >-
            final: the study's last epoch; last_k: per seed, the mean over the study's later
            epochs, its last k = max(1, round(statistics.last_fraction x its epochs)); {from, to}:
            per seed, the mean over those epochs of the thesis's schedule for the study (100
            epochs; 350 in the normalization study), read as an interval of training and mapped
            onto the study's epochs whose intervals overlap it (81-100 of 100: epochs 9-10 of 10).
          oneOf:
            - {enum: [final, last_k]}
            - type: object
              additionalProperties: false
              required: [from, to]
              properties:
                from: {type: integer, minimum: 1}
                to: {type: integer, minimum: 1}
        claim:
          description: >-
            better / worse: the algorithm's mean is higher / lower than each of `versus`'s.
            best / worst: higher / lower than every other algorithm the study runs on the
            environment (or those of `versus`). normalization_better / normalization_worse: its
            normalized arm higher / lower than its unnormalized one. big_better / small_better:
            its big-network arm higher than its small one / lower. overestimates /
            underestimates: its value estimate V above / below the discounted return J it
            achieves (metric: value_estimate). Higher means a higher mean of the metric.
          enum: [better, worse, best, worst, normalization_better, normalization_worse, big_better, small_better, overestimates, underestimates]
        algorithm: {type: string, pattern: "^[a-z0-9][a-z0-9_]*$"}
        versus:
          type: array
          minItems: 1
          uniqueItems: true
          items: {type: string, pattern: "^[a-z0-9][a-z0-9_]*$"}
        variant:
          enum: [normalized, unnormalized, small, big]
          description: >-
            better, worse, best, worst in the normalization or network study (which run two
            variants of each algorithm): the variant of both sides (e.g. "without normalization,
            TRPO is best" -> unnormalized). Required there, not allowed elsewhere.
        note: {type: string, description: "how the sentence was read, where that is not obvious"}
      allOf:
        - if: {properties: {claim: {enum: [better, worse, best, worst]}, study: {enum: [normalization, network]}}}
          then: {required: [variant]}
          else: {not: {required: [variant]}}
        - if: {properties: {claim: {enum: [better, worse]}}}
          then: {required: [versus]}
        - if: {properties: {claim: {enum: [normalization_better, normalization_worse]}}}
          then: {properties: {study: {const: normalization}}, not: {required: [versus]}}
        - if: {properties: {claim: {enum: [big_better, small_better]}}}
          then: {properties: {study: {const: network}}, not: {required: [versus]}}
        - if: {properties: {claim: {enum: [overestimates, underestimates]}}}
          then: {properties: {metric: {const: value_estimate}}, not: {required: [versus]}}
