# Found by the scenario fuzzer (CI of stop 23): adc_bits was cast to int before its range check.
base: paper-controllable-sat.yaml
name: adc-bits-beyond-int
sensor:
  errors: potentiometer
  potentiometer:
    adc_bits: 1e63
