%YAML:1.0
-era_ma%YAM, 0., 500., 240.trix: ,!