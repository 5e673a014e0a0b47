// Linked with one layer's library whole and only the layers below it (CMakeLists.txt,
// aeromol_layer): building it proves the layer calls nothing above itself.
int main() { return 0; }
