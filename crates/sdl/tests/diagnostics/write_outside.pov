#version 3.7;
#fopen F "/etc/strahl_test_output" write
