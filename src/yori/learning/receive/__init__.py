"""Box receiving from human demonstrations (seed chapter 5, AVID).

Pipeline: keypoint streams (:mod:`.keypoints`) -> simplified planar skeleton (:mod:`.skeleton`)
-> Froude-scaled retargeting onto the robot arm's pitch plane (:mod:`.retarget`) -> joint
velocities, accelerations and inverse-dynamics torques (:mod:`.demo`) -> a demonstration set
(:mod:`.dataset`, made by the human receiving model of :mod:`.human_model`) -> policy training
data (:mod:`.episodes`) -> a Diffusion Policy (:mod:`.diffusion`) and a Latent Plan Transformer
(:mod:`.lpt`), trained on CPU (:mod:`.train`), saved and shipped (:mod:`.weights_io`), run in
closed loop (:mod:`.runtime`) as the ``receive`` skill's plan (:mod:`.plan`, :mod:`.segments`);
scored on held-out demonstrations (:mod:`.evaluate`); BlazePose keypoints of real video
(:mod:`.detect`, the ``pose`` extra). See ``docs/receive.md``.
"""
