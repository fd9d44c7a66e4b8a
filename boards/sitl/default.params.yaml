# SITL board parameters (the defaults of every module.yaml apply unless set here).
LOG_ENABLE: true
